cmake_minimum_required(VERSION 3.16)
project(rail_planner VERSION 0.1.0 LANGUAGES CXX)

# catkin needs a python with catkin_pkg; a pyenv shim on PATH has none (PLATFORM.md).
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "")
endif()

option(RAIL_PLANNER_BUILD_TESTS "Build the GoogleTest suite" ON)
option(RAIL_PLANNER_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(RAIL_PLANNER_BUILD_CLI "Build the rail_planner command line" ON)
option(RAIL_PLANNER_BUILD_ROS "Build the ROS 1 parts (when catkin is found)" ON)
option(RAIL_PLANNER_BUILD_LCM "Build the LCM parts (when lcm is found)" ON)
option(RAIL_PLANNER_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

# A compiler cache, when the machine has one (a developer convenience; CI
# machines without ccache build the same way).
find_program(RAIL_PLANNER_CCACHE ccache)
if(RAIL_PLANNER_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${RAIL_PLANNER_CCACHE})
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FeatureSummary)
include(cmake/RailPlannerWarnings.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.65 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 QUIET)

# ---------------------------------------------------------------- catkin ----
set(RAIL_PLANNER_WITH_ROS OFF)
if(RAIL_PLANNER_BUILD_ROS)
  # catkin snapshots the devel space's environment (the env.sh that rostest
  # and catkin's other ctest entries run under) when it is found, and a setup
  # file only adds the directories that exist then. On a fresh build tree the
  # Python messages do not exist yet, so the snapshot would lack PYTHONPATH and
  # rospy nodes in rostests could not import our messages until a second
  # configure. Making the directory first gives the snapshot its PYTHONPATH.
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/devel/lib/python3/dist-packages)
  find_package(catkin QUIET COMPONENTS roscpp std_msgs geometry_msgs visualization_msgs message_generation)
  if(catkin_FOUND)
    set(RAIL_PLANNER_WITH_ROS ON)
  endif()
endif()
if(RAIL_PLANNER_WITH_ROS)
  # Messages (ros/msg) are declared before catkin_package, as catkin requires.
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros/messages.cmake)
    include(ros/messages.cmake)
  endif()
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES rail_planner_core
    CATKIN_DEPENDS roscpp std_msgs geometry_msgs visualization_msgs ${RAIL_PLANNER_ROS_RUN_DEPENDS})
endif()
add_feature_info(ROS RAIL_PLANNER_WITH_ROS "ROS 1 node (rosrun rail_planner node)")

set(RAIL_PLANNER_WITH_LCM OFF)
if(RAIL_PLANNER_BUILD_LCM)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(LCM QUIET IMPORTED_TARGET lcm)
    find_program(LCM_GEN lcm-gen)
    if(LCM_FOUND AND LCM_GEN)
      set(RAIL_PLANNER_WITH_LCM ON)
    endif()
  endif()
endif()
add_feature_info(LCM RAIL_PLANNER_WITH_LCM "LCM message types and bridge")

# ------------------------------------------------------------ core library --
# Each module owns src/<module>/CMakeLists.txt, which adds its sources to this
# target with target_sources(); the list stays explicit, file by file.
add_library(rail_planner_core)
add_library(rail_planner::core ALIAS rail_planner_core)
set_target_properties(rail_planner_core PROPERTIES
  OUTPUT_NAME rail_planner_core
  POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME core)
target_compile_features(rail_planner_core PUBLIC cxx_std_17)
target_include_directories(rail_planner_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rail_planner_core
  PUBLIC Eigen3::Eigen Boost::headers
  PRIVATE yaml-cpp)
rail_planner_set_warnings(rail_planner_core)

foreach(module common track timing routing reservation planning coordination tasks validation uwb localization io session sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

# -------------------------------------------------------------------- cli ---
if(RAIL_PLANNER_BUILD_CLI)
  add_subdirectory(src/cli)
endif()

# ------------------------------------------------------------ ROS and LCM ---
if(RAIL_PLANNER_WITH_ROS OR RAIL_PLANNER_WITH_LCM)
  add_subdirectory(adapters)  # what both adapters share, without ROS or LCM
endif()
if(RAIL_PLANNER_WITH_ROS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ros/CMakeLists.txt)
  add_subdirectory(ros)
endif()
if(RAIL_PLANNER_WITH_LCM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/lcm/CMakeLists.txt)
  add_subdirectory(lcm)
endif()

# --------------------------------------------------------- tests, benches ---
if(RAIL_PLANNER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(RAIL_PLANNER_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ skipped")
  endif()
endif()
if(RAIL_PLANNER_BUILD_FUZZ)
  add_subdirectory(test/fuzz)
endif()

# ---------------------------------------------------------------- install ---
install(TARGETS rail_planner_core EXPORT rail_planner-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/rail_planner DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(RAIL_PLANNER_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rail_planner)
install(EXPORT rail_planner-targets NAMESPACE rail_planner:: DESTINATION ${RAIL_PLANNER_CMAKE_DIR})
configure_package_config_file(cmake/rail_planner-config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rail_planner-config.cmake
  INSTALL_DESTINATION ${RAIL_PLANNER_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rail_planner-config-version.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/rail_planner-config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rail_planner-config-version.cmake
  DESTINATION ${RAIL_PLANNER_CMAKE_DIR})
install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rail_planner/config)

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES)
