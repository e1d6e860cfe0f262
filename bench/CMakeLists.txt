# Whole-system benchmarks (docs/performance.md); `./usar bench NAME` runs build/bench/NAME, so each
# subfolder builds elsewhere (build/bench/NAME is the program). Every bench, these and the
# services' Google Benchmark binaries, prints its figures with bench/support.
add_subdirectory(support ${CMAKE_CURRENT_BINARY_DIR}/support)
add_subdirectory(fleet ${CMAKE_CURRENT_BINARY_DIR}/fleet_bench)
add_subdirectory(loop ${CMAKE_CURRENT_BINARY_DIR}/loop_bench)
add_subdirectory(bridge ${CMAKE_CURRENT_BINARY_DIR}/bridge_bench)
