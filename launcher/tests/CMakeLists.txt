# The restart policy without processes: backoff, budget per window, fatal services.
usar_gtest(launcher_restart_policy_test SOURCES restart_policy_test.cpp LINK launcher_core)
# The live table without DDS: fits any terminal, most urgent robots first, log-line filter.
usar_gtest(launcher_fleet_display_test SOURCES fleet_display_test.cpp LINK launcher_core)
# What a person sees: the live table in a tmux pane of 120x40 at 3 and at 100 robots, and one
# summary line per 10 s off a terminal (needs tmux and the service programs).
usar_test(NAME launcher_tui_3_robots_test DDS TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tui_test.sh ${CMAKE_BINARY_DIR}/bin tty 3)
usar_test(NAME launcher_tui_100_robots_test DDS TIMEOUT 150
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tui_test.sh ${CMAKE_BINARY_DIR}/bin tty 100
          --set world.generator.width_m=63 --set world.generator.height_m=63 --set controller.robots_per_process=50)
usar_test(NAME launcher_summary_lines_test DDS TIMEOUT 120
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tui_test.sh ${CMAKE_BINARY_DIR}/bin log)
# The fault-injection checks without processes or DDS (launcher/faults/core).
usar_gtest(launcher_fault_checks_test SOURCES ../faults/tests/fault_checks_test.cpp LINK faults_core)
# Fault injection, the short versions (issue 21, item 5; ./usar faults is the long one): three
# kill -9 of random services but the sim (seeded), real time and lockstep, checked by usar_faults.
usar_test(NAME launcher_faults_realtime_test DDS TIMEOUT 180
  COMMAND $<TARGET_FILE:usar_faults> --kills 3 --seed 2112 --min-wait 0.5 --max-wait 2)
usar_test(NAME launcher_faults_lockstep_test DDS TIMEOUT 180
  COMMAND $<TARGET_FILE:usar_faults> --lockstep --kills 3 --seed 2112 --min-wait 0.5 --max-wait 2)
# A stop sent at once after a spawn, before the service's signal handlers exist, stops it cleanly
# (the launcher starts services with SIGTERM/SIGINT blocked; node::install_signal_handlers() unblocks).
add_executable(launcher_signal_probe signal_probe.cpp)
target_link_libraries(launcher_signal_probe PRIVATE usar_node)
usar_warnings(launcher_signal_probe)
set_target_properties(launcher_signal_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
usar_gtest(launcher_stop_signals_test SOURCES stop_signals_test.cpp LINK launcher_lib usar_test_support TIMEOUT 120)
target_compile_definitions(launcher_stop_signals_test PRIVATE USAR_PROBE_DIR="${CMAKE_BINARY_DIR}/tests")
add_dependencies(launcher_stop_signals_test launcher_signal_probe)
