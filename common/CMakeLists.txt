# usar_common_core: geometry, sim time, RNG, parameters, logging, DDS/QoS descriptions, the command-line parser,
# the occupancy grid (thesis 4.8.2) that robots build and the HMI bridge merges.
usar_core_library(usar_common_core
  SOURCES core/log.cpp core/params.cpp core/dds_config.cpp core/handshake_watch.cpp core/rtps_ports.cpp core/occupancy_grid.cpp core/searched_area.cpp core/robot_status.cpp core/args.cpp
          core/progress.cpp
  DEPENDS Eigen3::Eigen Threads::Threads)

# usar_yaml: the strict YAML reader every config loader uses.
add_library(usar_yaml STATIC config/yaml_reader.cpp)
target_include_directories(usar_yaml PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_yaml PUBLIC usar_common_core yaml-cpp)
usar_warnings(usar_yaml)

# usar_dds: the thin Fast DDS layer: participant, QoS roles, typed readers/writers, topic table.
add_library(usar_dds STATIC dds/participant.cpp dds/peer_authentication.cpp dds/qos.cpp dds/topics.cpp dds/convert.cpp dds/perception_convert.cpp dds/command_convert.cpp dds/key_filter.cpp)
target_include_directories(usar_dds PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_dds PUBLIC usar_common_core usar_idl fastrtps fastcdr)
usar_warnings(usar_dds)

# usar_process: child processes (plain POSIX): spawn, own process group, output to a
# file or as lines, wait, stop (SIGTERM, then SIGKILL), no orphans.
add_library(usar_process STATIC process/child_process.cpp)
target_include_directories(usar_process PUBLIC ${CMAKE_SOURCE_DIR})
usar_warnings(usar_process)
# The shared journal and missions (common/journal).
add_subdirectory(journal)
# The lockstep protocol: its generic core (usar_lockstep_core) and the nodes' DDS plumbing.
add_subdirectory(lockstep)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
