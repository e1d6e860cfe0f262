# `./usar bench fleet --robots N [--seconds S]`: the whole system at fleet scale (fleet_main.cpp).
usar_core_library(fleet_bench_core SOURCES core/fleet_plan.cpp core/alert_latency.cpp core/stream_figures.cpp
                  DEPENDS bench_support)

find_package(Boost 1.74 REQUIRED)
add_executable(fleet fleet_main.cpp)
target_link_libraries(fleet PRIVATE fleet_bench_core recorder_dds usar_profile usar_dds usar_process Boost::boost
                                    nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(fleet PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
usar_warnings(fleet)
add_dependencies(fleet usar_launch usar_sim usar_controller usar_intervention usar_bridge)

if(BUILD_TESTING)
  usar_gtest(fleet_bench_core_test SOURCES tests/fleet_core_test.cpp LINK fleet_bench_core)
  # N=3 for a few seconds: the run completes and every output field parses (no timing thresholds).
  usar_test(NAME fleet_bench_smoke
            COMMAND ${CMAKE_COMMAND} -DFLEET=$<TARGET_FILE:fleet> -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/fleet_smoke.cmake
            DDS TIMEOUT 240 LABELS bench-smoke)
  # `./usar bench fleet --help` never builds (tests/usar_help.cmake).
  usar_test(NAME usar_bench_help_test
            COMMAND ${CMAKE_COMMAND} -DUSAR=${CMAKE_SOURCE_DIR}/usar -DBUILD=${CMAKE_BINARY_DIR}
                    -DWORK=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/usar_help.cmake
            TIMEOUT 60)
endif()
