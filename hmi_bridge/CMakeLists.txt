# HMI bridge: validation, aggregation and protocol cores (bridge_core: no
# middleware, no sockets), the network server (bridge_server: Boost.Beast),
# its profile section, the IDL conversions (bridge_convert) and the DDS node
# (usar_bridge).
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)  # operator tokens' digests and constant-time compare (core/operator_auth)

set(schema_json
  ${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/schemas/foxglove.FrameTransforms.json
  ${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/schemas/foxglove.Grid.json
  ${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/schemas/foxglove.LaserScan.json
  ${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/schemas/foxglove.SceneUpdate.json)
set(schema_cpp ${CMAKE_BINARY_DIR}/generated/foxglove_schemas.cpp)
add_custom_command(OUTPUT ${schema_cpp}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/schemas -DOUT=${schema_cpp}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/embed_schemas.cmake
  DEPENDS ${schema_json} ${CMAKE_CURRENT_SOURCE_DIR}/core/foxglove/embed_schemas.cmake
  COMMENT "Embedding Foxglove JSON schemas" VERBATIM)

usar_core_library(bridge_core
  SOURCES core/commands.cpp core/command_gateway.cpp core/command_ledger.cpp core/fleet_knowledge.cpp core/reply_tracker.cpp core/route_gate.cpp core/interaction_counter.cpp core/rate_limiter.cpp core/operator_intake.cpp core/command_inbox.cpp
          core/victim_registry.cpp core/bridge_journal.cpp core/fleet_view.cpp core/outbound_queue.cpp core/json_commands.cpp
          core/merged_map.cpp core/searched_layer.cpp core/periodic_schedule.cpp core/client_topics.cpp core/operator_auth.cpp core/foxglove/protocol.cpp core/foxglove/viz.cpp ${schema_cpp}
  DEPENDS usar_common_core usar_journal controller_core nlohmann_json::nlohmann_json OpenSSL::Crypto)

add_library(bridge_server STATIC server/ws_server.cpp)
target_include_directories(bridge_server PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bridge_server PUBLIC bridge_core Boost::boost OpenSSL::SSL Threads::Threads)
usar_warnings(bridge_server)

add_library(bridge_config STATIC config/bridge_config_yaml.cpp)
target_include_directories(bridge_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bridge_config PUBLIC usar_yaml)
usar_warnings(bridge_config)

# The operators' token file (hmi.auth.tokens_file): read by the bridge only, at start.
add_library(bridge_tokens_config STATIC config/operator_tokens_yaml.cpp)
target_include_directories(bridge_tokens_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bridge_tokens_config PUBLIC usar_yaml bridge_core)
usar_warnings(bridge_tokens_config)

# The IDL <-> core conversions of the operator API and the bridge's aggregates, one per
# message: the bridge node and the programs that speak the operator API (usar_operator,
# usar_trials) link this, not the node (its WebSocket server, Boost).
add_library(bridge_convert STATIC convert/bridge_convert.cpp)
target_include_directories(bridge_convert PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bridge_convert PUBLIC bridge_core usar_dds)
usar_warnings(bridge_convert)

# The node, one class per part (bridge_node.cpp says the lock order): the WebSocket side
# (console_server), the DDS inputs (bridge_inputs), the command path with the victim registry
# (command_path, registry_publisher), the fleet aggregate (fleet_monitor), the merged map
# (merged_map_publisher), WebSocket client messages (client_commands) and the sim clock.
add_library(bridge_node STATIC node/bridge_node.cpp node/bridge_inputs.cpp node/client_commands.cpp node/command_path.cpp node/journal_open.cpp
            node/console_server.cpp node/fleet_monitor.cpp node/merged_map_publisher.cpp node/registry_publisher.cpp
            node/sim_clock.cpp)
target_link_libraries(bridge_node PUBLIC bridge_core bridge_convert bridge_server bridge_tokens_config usar_node usar_dds usar_idl_bundle usar_lockstep_node)
target_compile_definitions(bridge_node PRIVATE USAR_WEB_ROOT="${CMAKE_BINARY_DIR}/web")
usar_warnings(bridge_node)

add_executable(usar_bridge_token tools/usar_bridge_token.cpp)
target_link_libraries(usar_bridge_token PRIVATE bridge_tokens_config)
usar_warnings(usar_bridge_token)

add_executable(usar_bridge node/main.cpp)
target_link_libraries(usar_bridge PRIVATE bridge_node)
usar_warnings(usar_bridge)

if(BUILD_TESTING)
  usar_gtest(bridge_core_test SOURCES tests/bridge_core_test.cpp tests/command_gateway_test.cpp tests/validation_test.cpp tests/protocol_test.cpp
             tests/merged_map_test.cpp tests/sparse_merged_map_test.cpp tests/merged_map_display_test.cpp tests/node_decisions_test.cpp tests/operator_auth_test.cpp tests/rate_limiter_test.cpp tests/operator_intake_test.cpp tests/command_inbox_test.cpp tests/route_gate_test.cpp tests/reply_wait_test.cpp tests/bridge_journal_test.cpp
             tests/command_json_test.cpp tests/victim_registry_index_test.cpp tests/command_ledger_memory_test.cpp LINK bridge_core)
  target_compile_definitions(bridge_core_test PRIVATE USAR_OCCUPANCY_VECTORS="${USAR_OCCUPANCY_VECTORS}"
                                                   USAR_OPERATOR_IDL="${CMAKE_SOURCE_DIR}/idl/usar_msgs/operator.idl")
  usar_gtest(bridge_convert_test SOURCES tests/convert_test.cpp LINK bridge_convert)
  usar_gtest(bridge_server_test SOURCES tests/ws_server_test.cpp LINK bridge_server nlohmann_json::nlohmann_json TIMEOUT 60)
  # The victim registry's merge at 10 / 1,000 / 10,000 records, grid against the linear scan (docs/performance.md).
  usar_benchmark(bridge_registry_bench SOURCES bench/registry_bench.cpp LINK bridge_core bench_gbench)
  # The merged map's display() per publish cycle, kept images against the full rebuild (docs/performance.md).
  usar_benchmark(bridge_map_display_bench SOURCES bench/map_display_bench.cpp LINK bridge_core bench_gbench)
endif()

add_subdirectory(web)
