# The restart policy without processes: backoff, budget per window, fatal services.
usar_gtest(launcher_restart_policy_test SOURCES restart_policy_test.cpp LINK launcher_core)
# The live table without DDS: fits any terminal, most urgent robots first, log-line filter.
usar_gtest(launcher_fleet_display_test SOURCES fleet_display_test.cpp LINK launcher_core)
