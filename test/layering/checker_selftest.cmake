# Runs cmake/check_layering.cmake on a small tree written here: first with one
# violation of each kind (it must fail and name exactly those), then with them
# removed (it must pass).
#   -DCHECKER=<check_layering.cmake> -DWORK_DIR=<scratch directory>
file(REMOVE_RECURSE "${WORK_DIR}")
function(write path text)
  file(WRITE "${WORK_DIR}/${path}" "${text}\n")
endfunction()
write(CMakeLists.txt "foreach(module common track planning session)\nendforeach()")
write(include/rail_planner/common/types.hpp "#include <vector>")
write(include/rail_planner/track/map.hpp "#include \"rail_planner/common/types.hpp\"")
write(src/track/internal/grid.hpp "#pragma once")
write(src/track/map.cpp "#include \"track/internal/grid.hpp\"\n#include \"internal/grid.hpp\"")
write(src/planning/planner.cpp "#include \"rail_planner/track/map.hpp\"\n#include <yaml-cpp/yaml.h>")
write(src/session/session.cpp "#include \"rail_planner/planning/planner.hpp\"")
write(test/track/map_test.cpp "#include \"track/internal/grid.hpp\"")
# The violations: an include upwards, another module's internal/ from a module,
# from a front end and from another area's tests.
write(include/rail_planner/track/bad.hpp "#include \"rail_planner/planning/planner.hpp\"")
write(src/planning/bad.cpp "#include   \"track/internal/grid.hpp\"")
write(src/cli/bad.cpp "#include <track/internal/grid.hpp>")
write(test/planning/bad_test.cpp "#include \"track/internal/grid.hpp\"")

execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${WORK_DIR} -P ${CHECKER}
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("with violations: exit ${code}\n${out}${err}")
if(code EQUAL 0)
  message(FATAL_ERROR "the checker passed a tree with violations")
endif()
foreach(expected
    "include/rail_planner/track/bad.hpp: #include \"rail_planner/planning/planner.hpp\": track may not include planning, which comes after it"
    "src/planning/bad.cpp: #include \"track/internal/grid.hpp\": planning may not include track's internal/"
    "src/cli/bad.cpp: #include \"track/internal/grid.hpp\": src/cli may not include track's internal/"
    "test/planning/bad_test.cpp: #include \"track/internal/grid.hpp\": planning may not include track's internal/"
    "4 include\\(s\\) against the module order")
  if(NOT err MATCHES "${expected}")
    message(FATAL_ERROR "the checker did not report: ${expected}")
  endif()
endforeach()

file(REMOVE "${WORK_DIR}/include/rail_planner/track/bad.hpp" "${WORK_DIR}/src/planning/bad.cpp"
  "${WORK_DIR}/src/cli/bad.cpp" "${WORK_DIR}/test/planning/bad_test.cpp")
execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${WORK_DIR} -P ${CHECKER}
  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("without: exit ${code}\n${out}${err}")
if(NOT code EQUAL 0)
  message(FATAL_ERROR "the checker failed a tree without violations")
endif()
