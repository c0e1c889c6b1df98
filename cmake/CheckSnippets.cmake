# The README's code snippets are the marked parts of examples/snippets/*.cpp (between
# "// [readme]" and "// [/readme]", less their indentation), which tests compile and run; this
# fails when the README's copy of one differs from its file.
# Usage: cmake -DSOURCE_DIR=<repo> -P CheckSnippets.cmake
file(READ "${SOURCE_DIR}/README.md" readme)
string(FIND "${readme}" "examples/snippets/" linked)
if(linked EQUAL -1)
  message("SKIPPED: README.md does not show examples/snippets/ yet")
  return()
endif()
file(GLOB snippets "${SOURCE_DIR}/examples/snippets/*.cpp")
foreach(file ${snippets})
  file(READ "${file}" content)
  string(FIND "${content}" "// [readme]\n" begin)
  string(FIND "${content}" "// [/readme]" end)
  get_filename_component(name "${file}" NAME)
  if(begin EQUAL -1 OR end LESS begin)
    message(FATAL_ERROR "examples/snippets/${name} has no // [readme] ... // [/readme] part")
  endif()
  math(EXPR begin "${begin} + 12")
  math(EXPR length "${end} - ${begin}")
  string(SUBSTRING "${content}" ${begin} ${length} text)
  string(REGEX REPLACE " +$" "" text "${text}")  # the end marker's indentation
  string(REPLACE "\n  " "\n" text "\n${text}")
  string(SUBSTRING "${text}" 1 -1 text)
  string(FIND "${readme}" "${text}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "README.md's copy of examples/snippets/${name} differs from the file; "
                        "its part between the markers is:\n${text}")
  endif()
  message(STATUS "README.md shows examples/snippets/${name} as it is")
endforeach()
