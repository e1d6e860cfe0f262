# The HMI bridge under load (docs/operator-api.md): `./usar bench bridge_load` (robots' status and
# map updates to WebSocket clients, against a plain DDS reader in the same run) and
# `./usar bench flood` (one participant floods operator commands, another operator is timed).
find_package(Boost 1.74 REQUIRED)
add_executable(bridge_load bridge_load.cpp)
target_link_libraries(bridge_load PRIVATE bench_support usar_profile usar_dds usar_process Boost::boost
                                          nlohmann_json::nlohmann_json Threads::Threads)
set_target_properties(bridge_load PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
usar_warnings(bridge_load)
add_dependencies(bridge_load usar_bridge)

add_executable(flood command_flood.cpp)
target_link_libraries(flood PRIVATE bench_support bridge_core usar_profile usar_dds usar_process Threads::Threads)
set_target_properties(flood PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
usar_warnings(flood)
add_dependencies(flood usar_sim usar_controller usar_bridge)

if(BUILD_TESTING)
  # No starvation (every calm command answered, none refused by the intake's rate limit or a full
  # queue), bounded refusals and the flood's accepted commands within what the limit admits,
  # asserted; the 100-ms p99 is the bench's (timing on a shared CI machine is the machine's, see
  # docs/operator-api.md "Rate limits").
  usar_test(NAME bridge_flood_smoke COMMAND $<TARGET_FILE:flood> --seconds 3 --rate 10000 --max-p99-ms 0
            DDS TIMEOUT 120 LABELS bench-smoke)
  usar_test(NAME bridge_load_smoke COMMAND $<TARGET_FILE:bridge_load> --robots 10 --clients 2 --seconds 2
            DDS TIMEOUT 120 LABELS bench-smoke)
endif()
