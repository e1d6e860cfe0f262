# HMI bridge: validation, aggregation and protocol cores (bridge_core, no
# middleware), its profile section and the DDS node (usar_bridge).
usar_core_library(bridge_core SOURCES core/fleet_view.cpp DEPENDS usar_common_core)

add_library(bridge_config STATIC config/bridge_config_yaml.cpp)
target_include_directories(bridge_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(bridge_config PUBLIC usar_yaml)
usar_warnings(bridge_config)

add_library(bridge_node STATIC node/bridge_node.cpp)
target_link_libraries(bridge_node PUBLIC bridge_core usar_node)
usar_warnings(bridge_node)

add_executable(usar_bridge node/main.cpp)
target_link_libraries(usar_bridge PRIVATE bridge_node)
usar_warnings(usar_bridge)
