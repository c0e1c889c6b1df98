# rmpc::report: the HTML report of runs (rmpc report): the runs read back and checked against
# their scenario, the data as JSON, and the page with three.js, uPlot and report/src inlined;
# and the page of a campaign's results (rmpc report --campaign), with uPlot only.
# The libraries come from report/node_modules (npm ci, run by tools/install-deps.sh); nothing is
# fetched at build time, so a missing one stops the configuration here.
set(RMPC_REPORT_DIR "${PROJECT_SOURCE_DIR}/report" CACHE PATH "The report's front end (report/)")
# They are installed under share/rmpc/report, where ReportAssets::default_dir finds them.
foreach(asset node_modules/three/build/three.module.min.js
              node_modules/three/examples/jsm/controls/OrbitControls.js
              node_modules/uplot/dist/uPlot.iife.min.js node_modules/uplot/dist/uPlot.min.css
              src/dom.js src/report.js src/campaign.js src/report.css)
  if(NOT EXISTS "${RMPC_REPORT_DIR}/${asset}")
    message(FATAL_ERROR "${RMPC_REPORT_DIR}/${asset} is missing: install the report's libraries "
                        "with `bash tools/install-deps.sh` (or `npm ci --prefix ${RMPC_REPORT_DIR}`)")
  endif()
  if(RMPC_INSTALL)
    get_filename_component(dir "${asset}" DIRECTORY)
    install(FILES "${RMPC_REPORT_DIR}/${asset}" DESTINATION "${RMPC_INSTALL_REPORTDIR}/${dir}"
            COMPONENT runtime)
  endif()
endforeach()
file(RELATIVE_PATH report_from_bin "/prefix/${CMAKE_INSTALL_BINDIR}"
                                   "/prefix/${RMPC_INSTALL_REPORTDIR}")

add_library(rmpc_report src/campaign_report.cpp src/html_report.cpp src/report_assets.cpp
                        src/report_json.cpp src/report_run.cpp)
add_library(rmpc::report ALIAS rmpc_report)
target_include_directories(rmpc_report
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE src)
target_compile_features(rmpc_report PUBLIC cxx_std_20)
target_compile_definitions(rmpc_report PRIVATE RMPC_REPORT_DIR="${RMPC_REPORT_DIR}"
  RMPC_REPORT_FROM_BIN="${report_from_bin}"
  RMPC_REPORT_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/${RMPC_INSTALL_REPORTDIR}")
target_link_libraries(rmpc_report PUBLIC rmpc::sim rmpc::config rmpc::campaign
                                  PRIVATE rmpc::control fmt::fmt rmpc::compile_options)
