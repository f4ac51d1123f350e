# libFuzzer targets for the loaders (scripts/fuzz.sh builds and runs them).
# Configure a separate build with clang:
#   cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++ -DRAIL_PLANNER_BUILD_FUZZ=ON \
#         -DRAIL_PLANNER_BUILD_TESTS=OFF -DRAIL_PLANNER_BUILD_BENCH=OFF -DRAIL_PLANNER_BUILD_CLI=OFF
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RAIL_PLANNER_BUILD_FUZZ needs clang++ (libFuzzer); got ${CMAKE_CXX_COMPILER_ID}")
endif()

set(RAIL_PLANNER_FUZZ_SANITIZERS address,undefined)

# The loaders are fuzzed from an instrumented copy of the modules they live
# in (common/ and track/), taken from the core's own explicit source list:
# compiling only these keeps the fuzz build short.
get_target_property(rail_planner_core_sources rail_planner_core SOURCES)
set(rail_planner_fuzz_sources ${rail_planner_core_sources})
list(FILTER rail_planner_fuzz_sources INCLUDE REGEX "/src/(common|track)/")
add_library(rail_planner_fuzz_loaders STATIC ${rail_planner_fuzz_sources})
target_include_directories(rail_planner_fuzz_loaders
  PUBLIC ${PROJECT_SOURCE_DIR}/include
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_features(rail_planner_fuzz_loaders PUBLIC cxx_std_17)
target_link_libraries(rail_planner_fuzz_loaders PUBLIC Eigen3::Eigen Boost::headers PRIVATE yaml-cpp)
target_compile_options(rail_planner_fuzz_loaders PRIVATE
  -g -O1 -fno-omit-frame-pointer
  -fsanitize=fuzzer-no-link,${RAIL_PLANNER_FUZZ_SANITIZERS} -fno-sanitize-recover=all)

foreach(target fuzz_workshop_config fuzz_raster fuzz_moving_ai_map fuzz_moving_ai_scenario)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp)
  target_link_libraries(${target} PRIVATE rail_planner_fuzz_loaders)
  target_compile_options(${target} PRIVATE
    -g -O1 -fno-omit-frame-pointer
    -fsanitize=fuzzer,${RAIL_PLANNER_FUZZ_SANITIZERS} -fno-sanitize-recover=all)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,${RAIL_PLANNER_FUZZ_SANITIZERS})
endforeach()
