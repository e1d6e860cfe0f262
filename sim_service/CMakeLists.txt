# Simulation service: the thesis's USAR world in Bullet (sim_core), its YAML
# world files and profile section (sim_config), and the DDS node (usar_sim).
usar_core_library(sim_core
  SOURCES core/world.cpp core/box_geometry.cpp core/generator.cpp core/physics.cpp core/grid_rays.cpp
          core/bullet_rays.cpp core/ray_caster.cpp core/sensors.cpp core/odometry.cpp core/simulation.cpp core/coverage.cpp
          core/difficulty.cpp core/trial_selection.cpp core/loop_probe.cpp core/command_intake.cpp core/tick_output.cpp
  DEPENDS usar_common_core ${BULLET_LIBRARIES})
target_include_directories(sim_core SYSTEM PUBLIC ${BULLET_INCLUDE_DIRS})

add_library(sim_config STATIC config/sim_config_yaml.cpp config/world_yaml.cpp)
target_include_directories(sim_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(sim_config PUBLIC usar_yaml sim_core)
usar_warnings(sim_config)

# sim_render: draws worlds (with robot paths and coverage) to SVG and PNG (libpng).
find_package(PNG REQUIRED)
add_library(sim_render STATIC render/render.cpp)
target_link_libraries(sim_render PUBLIC sim_core PNG::PNG)
usar_warnings(sim_render)

# Tools: usar_render (world -> SVG/PNG), usar_worldgen (generate, rate and choose trial worlds).
add_executable(usar_render tools/usar_render.cpp)
target_link_libraries(usar_render PRIVATE sim_render sim_config usar_profile)
usar_warnings(usar_render)
add_executable(usar_worldgen tools/usar_worldgen.cpp)
target_link_libraries(usar_worldgen PRIVATE sim_render sim_config usar_profile)
usar_warnings(usar_worldgen)

add_library(sim_node STATIC node/sim_node.cpp node/sim_convert.cpp node/ros2_streams.cpp node/state_streams.cpp)
target_link_libraries(sim_node PUBLIC sim_core sim_config usar_node usar_dds usar_lockstep_node)
usar_warnings(sim_node)

add_executable(usar_sim node/main.cpp)
target_link_libraries(usar_sim PRIVATE sim_node)
usar_warnings(usar_sim)

if(BUILD_TESTING)
  usar_benchmark(sim_bench SOURCES bench/sim_bench.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_generator_test SOURCES tests/generator_test.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_sensors_test SOURCES tests/sensors_test.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_physics_test SOURCES tests/physics_test.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_simulation_test SOURCES tests/simulation_test.cpp LINK sim_core)
  usar_gtest(sim_loop_probe_test SOURCES tests/loop_probe_test.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_world_yaml_test SOURCES tests/world_yaml_test.cpp LINK sim_config)
  usar_gtest(sim_config_yaml_test SOURCES tests/sim_config_yaml_test.cpp LINK sim_config)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_state_batch_test SOURCES tests/state_batch_test.cpp LINK sim_node)
  usar_gtest(sim_dds_test SOURCES tests/sim_dds_test.cpp LINK usar_test_support usar_profile usar_dds sim_config DDS TIMEOUT 120)
  add_dependencies(sim_dds_test usar_sim)
  usar_gtest(sim_lockstep_determinism_test SOURCES tests/lockstep_determinism_test.cpp
             LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 300)
  add_dependencies(sim_lockstep_determinism_test usar_sim usar_controller)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_coverage_test SOURCES tests/coverage_test.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_difficulty_test SOURCES tests/difficulty_test.cpp LINK sim_core)
  usar_gtest(sim_partition_guard_test SOURCES tests/partition_guard_test.cpp LINK sim_core)
  usar_gtest(sim_command_intake_test SOURCES tests/command_intake_test.cpp LINK sim_core)
  usar_gtest(sim_tick_output_test SOURCES tests/tick_output_test.cpp LINK sim_core)
endif()

if(BUILD_TESTING)
  usar_gtest(sim_render_test SOURCES tests/render_test.cpp LINK sim_render sim_config usar_test_support)
  add_dependencies(sim_render_test usar_render usar_worldgen)
endif()
