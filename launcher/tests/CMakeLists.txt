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
