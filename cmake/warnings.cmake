# Warnings as errors in project code only (OpenCV, Eigen and doctest come in
# as SYSTEM include directories, so their headers do not trip these).
function(loom_project_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Wcast-align -Wformat=2 -Wimplicit-fallthrough -Werror)
endfunction()
