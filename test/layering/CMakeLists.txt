# The layering rule (docs/architecture.md), checked on the sources, and the
# checker itself checked on a made-up tree with known violations.
add_test(NAME layering.sources
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
add_test(NAME layering.checker_finds_violations
  COMMAND ${CMAKE_COMMAND} -DCHECKER=${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/tree
    -P ${CMAKE_CURRENT_SOURCE_DIR}/checker_selftest.cmake)
