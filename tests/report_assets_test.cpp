// ReportAssets::default_dir: an installed program finds the report's assets beside it
// (<bin>/../share/rmpc/report), wherever the installation is; a build-tree one the source tree's.
#include <catch2/catch.hpp>

#include <filesystem>

#include "rmpc/report/report_assets.h"

namespace fs = std::filesystem;

TEST_CASE("the report's assets are found beside an installed program, else in the source tree") {
  // This test program plays the installed one: <its folder>/../share/rmpc/report.
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const fs::path installed = (exe.parent_path() / RMPC_REPORT_FROM_BIN).lexically_normal();
  fs::remove_all(installed);
  CHECK(rmpc::report::ReportAssets::default_dir() == fs::path(RMPC_REPORT_DIR));

  for (const char* asset :
       {"node_modules/three/build/three.module.min.js",
        "node_modules/three/examples/jsm/controls/OrbitControls.js",
        "node_modules/uplot/dist/uPlot.iife.min.js", "node_modules/uplot/dist/uPlot.min.css",
        "src/dom.js", "src/report.js", "src/campaign.js", "src/report.css"}) {
    fs::create_directories((installed / asset).parent_path());
    fs::copy_file(fs::path(RMPC_REPORT_DIR) / asset, installed / asset,
                  fs::copy_options::overwrite_existing);
  }
  CHECK(rmpc::report::ReportAssets::default_dir() == installed);
  CHECK_NOTHROW(rmpc::report::ReportAssets::load(rmpc::report::ReportAssets::default_dir()));
  fs::remove_all(installed.parent_path().parent_path());  // <build>/share
}
