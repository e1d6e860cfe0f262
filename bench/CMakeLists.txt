# Whole-system benchmarks (docs/performance.md); `./usar bench NAME` runs build/bench/NAME, so each
# subfolder builds elsewhere (build/bench/NAME is the program).
add_subdirectory(fleet ${CMAKE_CURRENT_BINARY_DIR}/fleet_bench)
