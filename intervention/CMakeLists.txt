# Intervention alert service: recognisers and the alert lifecycle
# (intervention_core, no middleware), its profile section and the DDS node.
usar_core_library(intervention_core
  SOURCES core/recogniser_types.cpp core/recogniser.cpp core/alert_manager.cpp
  DEPENDS usar_common_core)

add_library(intervention_config STATIC config/intervention_config_yaml.cpp)
target_include_directories(intervention_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(intervention_config PUBLIC usar_yaml intervention_core)
usar_warnings(intervention_config)

add_library(intervention_node STATIC node/intervention_node.cpp)
target_link_libraries(intervention_node PUBLIC intervention_core usar_node)
usar_warnings(intervention_node)

add_executable(usar_intervention node/main.cpp)
target_link_libraries(usar_intervention PRIVATE intervention_node)
usar_warnings(usar_intervention)
