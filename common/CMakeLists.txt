# usar_common_core: geometry, sim time, RNG, parameters, logging, DDS/QoS descriptions,
# the occupancy grid (thesis 4.8.2) that robots build and the HMI bridge merges.
usar_core_library(usar_common_core
  SOURCES core/log.cpp core/params.cpp core/dds_config.cpp core/occupancy_grid.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)

# usar_yaml: the strict YAML reader every config loader uses.
add_library(usar_yaml STATIC config/yaml_reader.cpp)
target_include_directories(usar_yaml PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_yaml PUBLIC usar_common_core yaml-cpp)
usar_warnings(usar_yaml)

# usar_dds: the thin Fast DDS layer: participant, QoS roles, typed readers/writers, topic table.
add_library(usar_dds STATIC dds/participant.cpp dds/qos.cpp dds/topics.cpp dds/convert.cpp dds/perception_convert.cpp dds/key_filter.cpp)
target_include_directories(usar_dds PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_dds PUBLIC usar_common_core usar_idl fastrtps fastcdr)
usar_warnings(usar_dds)

# usar_profile: whole-system profiles (config/*.yaml) with `extends`, validated once.
add_library(usar_profile STATIC profile/profile.cpp)
target_include_directories(usar_profile PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(usar_profile PRIVATE USAR_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
target_link_libraries(usar_profile PUBLIC usar_yaml sim_config controller_config intervention_config bridge_config)
usar_warnings(usar_profile)

# usar_node: what every service's main() shares (argument parsing, signals, profile + participant setup).
add_library(usar_node STATIC node/node_main.cpp)
target_include_directories(usar_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_node PUBLIC usar_profile usar_dds)
usar_warnings(usar_node)

add_executable(usar_config tools/usar_config.cpp)
target_link_libraries(usar_config PRIVATE usar_profile)
usar_warnings(usar_config)


if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
