# Robot controller: schema-based autonomy, teleoperation and the mediator
# (controller_core, no middleware), its profile section and behaviour-set YAML
# (controller_config), and the DDS node (usar_controller), which can host many
# robots in one process.
usar_core_library(controller_core
  SOURCES
    core/schema_types.cpp
    core/schemas/motor_schema.cpp
    core/perception/obstacles.cpp
    core/perception/victims.cpp
    core/perception/landmarks.cpp
    core/behaviour.cpp
    core/fsm.cpp
    core/explore/search_map.cpp
    core/explore/frontier_explorer.cpp
    core/goal_selection.cpp
    core/teleop/joystick.cpp
    core/teleop/waypoint_manager.cpp
    core/mediator/mode_policy.cpp
    core/mediator/command_evaluator.cpp
    core/mediator/mediator.cpp
    core/drive.cpp
    core/controller.cpp
    core/publish_schedule.cpp
    core/frame_watch.cpp
    core/sim_pace.cpp
    core/held_replies.cpp
  DEPENDS usar_common_core)

add_library(controller_config STATIC config/controller_config_yaml.cpp config/behaviour_yaml.cpp
  config/operator_state_yaml.cpp)
target_include_directories(controller_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(controller_config PUBLIC usar_yaml controller_core usar_lockstep_core)
usar_warnings(controller_config)

add_library(controller_node STATIC
  node/controller_node.cpp
  node/hosted_robot.cpp
  node/controller_outputs.cpp
  node/registry_sync.cpp
  node/command_drain.cpp
  node/state_file.cpp
  node/controller_convert.cpp)
target_link_libraries(controller_node PUBLIC controller_core controller_config usar_node usar_dds usar_lockstep_node usar_journal)
usar_warnings(controller_node)

add_executable(usar_controller node/main.cpp)
target_link_libraries(usar_controller PRIVATE controller_node)
usar_warnings(usar_controller)

if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
