# The layering rule, checked (docs/architecture.md): run as
#   cmake -DSOURCE_DIR=<project root> -P cmake/check_layering.cmake
# Fails (naming every file and include) when
#   * a core module's header or source (include/rail_planner/<m>/, src/<m>/)
#     includes a module that comes after <m> in the module list of the top
#     CMakeLists.txt (`foreach(module ...)`: the one place the order is kept), or
#   * anything (core modules, cli, adapters, ros, lcm, bench, test/<area>)
#     includes another module's internal/ header: src/<m>/internal/ is <m>'s
#     own (and its tests' in test/<m>/).
# Reads files as text; needs no build and no network.
if(NOT DEFINED SOURCE_DIR)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=<project root> -P check_layering.cmake")
endif()

file(READ "${SOURCE_DIR}/CMakeLists.txt" top)
string(REGEX MATCH "foreach\\(module ([a-z_ ]+)\\)" found "${top}")
if(NOT found)
  message(FATAL_ERROR "no `foreach(module ...)` module list in ${SOURCE_DIR}/CMakeLists.txt")
endif()
string(REGEX REPLACE " +" ";" modules "${CMAKE_MATCH_1}")

set(violations "")
set(checked 0)

# check_file(<file> <owner> <rank>): <owner> is the module (or front end) the
# file belongs to; <rank> its index in the module list, -1 for a front end or
# a test (they may include every module, but no one's internal/).
function(check_file path owner rank)
  file(STRINGS "${path}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[\"<]")
  foreach(line IN LISTS lines)
    if(NOT line MATCHES "#[ \t]*include[ \t]*[\"<]([^\">]+)[\">]")
      continue()
    endif()
    set(included "${CMAKE_MATCH_1}")
    string(REGEX REPLACE "^rail_planner/" "" target "${included}")
    string(REGEX MATCH "^[a-z_]+" first "${target}")
    list(FIND modules "${first}" target_rank)
    if(target_rank LESS 0)
      continue()  # the file's own "internal/..." by relative path, or a third-party header
    endif()
    math(EXPR n "${checked} + 1")
    set(checked ${n} PARENT_SCOPE)
    file(RELATIVE_PATH shown "${SOURCE_DIR}" "${path}")
    if(rank GREATER_EQUAL 0 AND target_rank GREATER rank)
      list(APPEND violations "${shown}: #include \"${included}\": ${owner} may not include ${first}, which comes after it in the module order")
    endif()
    if(target MATCHES "/internal/" AND NOT first STREQUAL owner)
      list(APPEND violations "${shown}: #include \"${included}\": ${owner} may not include ${first}'s internal/ headers")
    endif()
  endforeach()
  set(violations "${violations}" PARENT_SCOPE)
endfunction()

set(index 0)
foreach(module IN LISTS modules)
  file(GLOB_RECURSE files
    "${SOURCE_DIR}/include/rail_planner/${module}/*"
    "${SOURCE_DIR}/src/${module}/*")
  foreach(path IN LISTS files)
    if(path MATCHES "\\.(h|hpp|cpp|cc)$")
      check_file("${path}" "${module}" ${index})
    endif()
  endforeach()
  math(EXPR index "${index} + 1")
endforeach()

# Front ends and tests: any module, but no one else's internal/.
foreach(dir src/cli adapters ros lcm bench test)
  file(GLOB_RECURSE files "${SOURCE_DIR}/${dir}/*")
  foreach(path IN LISTS files)
    if(NOT path MATCHES "\\.(h|hpp|cpp|cc)$")
      continue()
    endif()
    set(owner "${dir}")
    if(dir STREQUAL "test")  # test/<area>/... may use <area>'s internal/
      file(RELATIVE_PATH rel "${SOURCE_DIR}/test" "${path}")
      string(REGEX MATCH "^[a-z_]+" owner "${rel}")
    endif()
    check_file("${path}" "${owner}" -1)
  endforeach()
endforeach()

list(LENGTH violations count)
if(count GREATER 0)
  string(REPLACE ";" "\n  " shown "${violations}")
  message(FATAL_ERROR "layering: ${count} include(s) against the module order (${modules}):\n  ${shown}")
endif()
message(STATUS "layering: ${checked} includes of rail_planner modules checked against the order: ${modules}")
