# Controller tests: the core without DDS (formulas, invariants, closed loops
# against a toy world), the YAML of behaviour sets, and the node over DDS.
usar_gtest(controller_closed_loop_test SOURCES closed_loop_test.cpp LINK controller_core)
usar_gtest(controller_core_test
  SOURCES schemas_test.cpp perception_test.cpp fsm_explore_test.cpp teleop_behaviour_test.cpp mediator_test.cpp
  LINK controller_core)
usar_gtest(controller_tick_test SOURCES controller_test.cpp LINK controller_core)
# When a robot's outputs are published, the lockstep start's holds, stale frames (and the sim's pace) and the
# registry wait, without DDS.
usar_gtest(controller_publish_test SOURCES publish_schedule_test.cpp start_hold_test.cpp frame_watch_test.cpp sim_pace_test.cpp
  held_replies_test.cpp
  LINK controller_core)
# Its own binary: it replaces the global operator new to count allocations.
usar_gtest(controller_no_allocation_test SOURCES no_allocation_test.cpp LINK controller_core)
usar_gtest(controller_config_test SOURCES config_test.cpp LINK controller_config)
# What the operator set outlives the controller process: revision, state file, restore.
usar_gtest(controller_operator_state_test SOURCES operator_state_test.cpp LINK controller_config)
# The node's map samples: a snapshot's buffers stay with the process, not with every robot's message.
usar_gtest(controller_map_update_test SOURCES map_update_buffers_test.cpp LINK controller_node)
# The node over DDS: a real usar_controller process hosting two robots; the test plays sim and bridge.
usar_gtest(controller_node_test SOURCES controller_node_test.cpp
  LINK usar_test_support usar_profile usar_dds DDS TIMEOUT 180)
add_dependencies(controller_node_test usar_controller)
