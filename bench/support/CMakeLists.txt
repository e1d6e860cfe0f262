# One support library for every benchmark (`./usar bench`): percentiles and the same-run ratio,
# the memory guard, the result table and its JSON line, /proc sampling, starting the services
# (start_service) and the flags they share. No middleware.
usar_core_library(bench_support SOURCES stats.cpp memory_guard.cpp report.cpp proc.cpp run.cpp service.cpp
                  DEPENDS nlohmann_json::nlohmann_json usar_common_core usar_process)

if(BUILD_TESTING)
  usar_gtest(bench_support_test SOURCES tests/bench_support_test.cpp tests/service_test.cpp LINK bench_support)
  # The result-line checks of the bench-smoke tests, on good and bad fake output.
  usar_test(NAME bench_result_check_test
            COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/result_check_test
                    -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/result_check_test.cmake)
endif()

# The same figures for the Google Benchmark binaries (usar_benchmark): their ratios to same-run
# baselines and the result line.
if(BUILD_TESTING)
  add_library(bench_gbench STATIC gbench.cpp)
  target_link_libraries(bench_gbench PUBLIC bench_support benchmark::benchmark)
  usar_warnings(bench_gbench)
endif()
