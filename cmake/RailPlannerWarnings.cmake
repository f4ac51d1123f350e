# Warnings as in cartographer's cmake/functions.cmake.
function(rail_planner_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Werror=return-type -Werror=reorder)
endfunction()
