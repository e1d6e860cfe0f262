# The system level: what knows every service. It sits above the services (they
# link it only from their node/ programs), so common/ and the services never
# include one another in a cycle.

# usar_profile: whole-system profiles (config/*.yaml) with `extends`, validated once.
add_library(usar_profile STATIC profile/profile.cpp)
target_include_directories(usar_profile PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_definitions(usar_profile PRIVATE USAR_SOURCE_CONFIG_DIR="${CMAKE_SOURCE_DIR}/config")
target_link_libraries(usar_profile PUBLIC usar_yaml usar_journal sim_config controller_config intervention_config bridge_config)
usar_warnings(usar_profile)

# usar_node: what every service's main() shares: argument parsing, signals, loading the
# profile, error -> exit code. No DDS: a node links usar_dds itself.
add_library(usar_node STATIC node/node_main.cpp)
target_include_directories(usar_node PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_node PUBLIC usar_profile)
usar_warnings(usar_node)

add_executable(usar_config tools/usar_config.cpp)
target_link_libraries(usar_config PRIVATE usar_profile)
usar_warnings(usar_config)

if(BUILD_TESTING)
  usar_gtest(system_profile_test SOURCES tests/profile_test.cpp LINK usar_profile sim_config)
  usar_gtest(system_node_args_test SOURCES tests/node_args_test.cpp LINK usar_node)
endif()
