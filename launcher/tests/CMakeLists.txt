# The restart policy without processes: backoff, budget per window, fatal services.
usar_gtest(launcher_restart_policy_test SOURCES restart_policy_test.cpp LINK launcher_core)
