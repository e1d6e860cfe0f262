# Intervention alert service: recognisers and the alert lifecycle
# (intervention_core, no middleware), its profile section and the DDS node.
usar_core_library(intervention_core
  SOURCES core/intervention_config.cpp
          core/perception_memory.cpp
          core/recogniser_types.cpp
          core/recognisers/stuck.cpp
          core/recognisers/confused.cpp
          core/recognisers/victim_spotted.cpp
          core/recognisers/controller_offline.cpp
          core/recognisers/safe_stop.cpp
          core/recognisers/operator_neglect.cpp
          core/alert_manager.cpp
          core/attention.cpp
          core/journal.cpp
          core/intervention_service.cpp
          core/tick_sequencer.cpp
          core/input_backlog.cpp
  DEPENDS usar_common_core usar_lockstep_core usar_journal nlohmann_json::nlohmann_json)

add_library(intervention_config STATIC config/intervention_config_yaml.cpp)
target_include_directories(intervention_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(intervention_config PUBLIC usar_yaml intervention_core)
usar_warnings(intervention_config)

add_library(intervention_node STATIC node/intervention_node.cpp node/intervention_convert.cpp
            node/intervention_journal.cpp)
target_link_libraries(intervention_node PUBLIC intervention_core usar_node usar_dds usar_lockstep_node)
usar_warnings(intervention_node)

add_executable(usar_intervention node/main.cpp)
target_link_libraries(usar_intervention PRIVATE intervention_node)
usar_warnings(usar_intervention)

# Records what the service perceives of robots (frames and commands) as CSV,
# for recogniser tests and bug reports.
add_executable(usar_record_perception node/record_perception_main.cpp)
target_link_libraries(usar_record_perception PRIVATE intervention_node)
usar_warnings(usar_record_perception)

if(BUILD_TESTING)
  add_subdirectory(tests)
  usar_benchmark(intervention_bench SOURCES bench/intervention_bench.cpp LINK intervention_core)
endif()
