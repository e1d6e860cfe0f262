usar_gtest(common_yaml_test SOURCES yaml_reader_test.cpp LINK usar_yaml)
usar_gtest(common_core_test SOURCES core_test.cpp progress_test.cpp handshake_watch_test.cpp rtps_ports_test.cpp
  LINK usar_common_core)
usar_gtest(common_dds_test SOURCES dds_test.cpp key_filter_test.cpp key_filter_fleet_test.cpp
           LINK usar_dds usar_test_support DDS)
usar_gtest(common_occupancy_grid_test SOURCES occupancy_grid_test.cpp LINK usar_common_core)
usar_gtest(common_searched_area_test SOURCES searched_area_test.cpp LINK usar_common_core)
usar_gtest(common_process_test SOURCES child_process_test.cpp LINK usar_process TIMEOUT 120)
usar_gtest(common_args_test SOURCES args_test.cpp LINK usar_common_core)
# Both ends of every stream get compatible QoS from the topic table, in both clock modes (no DDS traffic).
usar_gtest(common_dds_qos_compat_test SOURCES qos_compat_test.cpp LINK usar_dds)

# The map rule's test vectors, written once and shared with the merged map's
# test (hmi_bridge/tests) and the console's (tests/js/console_units_test.cjs).
set(USAR_OCCUPANCY_VECTORS ${CMAKE_CURRENT_SOURCE_DIR}/data/occupancy_vectors.json CACHE INTERNAL
    "The occupancy map rule's test vectors")
usar_gtest(common_occupancy_vectors_test SOURCES occupancy_vectors_test.cpp
           LINK usar_common_core nlohmann_json::nlohmann_json)
target_compile_definitions(common_occupancy_vectors_test PRIVATE USAR_OCCUPANCY_VECTORS="${USAR_OCCUPANCY_VECTORS}")
usar_gtest(common_convert_test SOURCES convert_test.cpp command_convert_test.cpp LINK usar_dds)
# The tiled occupancy grid equals the dense grid it replaced (dense_occupancy_grid.h, the
# reference kept only here) on the vectors, a robot's scans and a consumer's updates.
usar_gtest(common_sparse_map_test SOURCES sparse_map_test.cpp LINK usar_common_core nlohmann_json::nlohmann_json)
target_compile_definitions(common_sparse_map_test PRIVATE USAR_OCCUPANCY_VECTORS="${USAR_OCCUPANCY_VECTORS}")
usar_gtest(common_journal_test SOURCES journal_test.cpp background_replacer_test.cpp LINK usar_journal)
