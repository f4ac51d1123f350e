find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared, read-only data lives: ../shared/data beside the checkout.
# Tests that need it GTEST_SKIP with the reason when it is absent.
get_filename_component(RAIL_PLANNER_SHARED_DATA_DIR
  "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

# rail_planner_add_test(<name> SOURCES a.cpp b.cpp [LIBS extra])
# One executable per area (STYLE.md 6); every TEST is registered with ctest.
function(rail_planner_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE rail_planner::core GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/config"
    TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}/test"
    SHARED_DATA_DIR="${RAIL_PLANNER_SHARED_DATA_DIR}")
  rail_planner_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

file(GLOB rail_planner_test_areas LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT rail_planner_test_areas)
foreach(area ${rail_planner_test_areas})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${area}
     AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt
     AND NOT area STREQUAL "cmake_export" AND NOT area STREQUAL "fuzz")
    add_subdirectory(${area})
  endif()
endforeach()
