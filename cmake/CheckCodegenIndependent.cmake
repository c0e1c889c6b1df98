# The generator (codegen/) builds on nothing of the runtime (runtime/): no codegen target links a
# runtime target, directly or through another, and no codegen source includes a runtime header.
# The dependency points runtime -> codegen only.
# Usage: cmake -DSOURCE_DIR=<repo> "-DRUNTIME_LINKS=<codegen target -> runtime target>;..."
#              -P CheckCodegenIndependent.cmake
set(failures)
foreach(link ${RUNTIME_LINKS})
  list(APPEND failures "links ${link}")
endforeach()
file(GLOB runtime_include_dirs LIST_DIRECTORIES true "${SOURCE_DIR}/runtime/*/include"
     "${SOURCE_DIR}/runtime/*/internal")
file(GLOB_RECURSE sources "${SOURCE_DIR}/codegen/*.h" "${SOURCE_DIR}/codegen/*.cpp")
foreach(source ${sources})
  file(STRINGS "${source}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
  foreach(line ${includes})
    string(REGEX REPLACE "^[^\"<]*[\"<]([^\">]+)[\">].*$" "\\1" header "${line}")
    foreach(dir ${runtime_include_dirs})
      if(EXISTS "${dir}/${header}")
        file(RELATIVE_PATH where "${SOURCE_DIR}" "${source}")
        file(RELATIVE_PATH what "${SOURCE_DIR}" "${dir}/${header}")
        list(APPEND failures "${where} includes ${what}")
      endif()
    endforeach()
  endforeach()
endforeach()
if(failures)
  list(JOIN failures "\n  " text)
  message(FATAL_ERROR "codegen/ depends on runtime/:\n  ${text}")
endif()
message(STATUS "codegen/ links and includes nothing of runtime/")
