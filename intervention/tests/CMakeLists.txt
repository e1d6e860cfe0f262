# Intervention service tests: cores without DDS, the profile section, and the
# running service with the real simulation over DDS.
usar_gtest(intervention_core_test
  SOURCES stuck_test.cpp confused_test.cpp victim_spotted_test.cpp controller_offline_test.cpp
          safe_stop_test.cpp operator_neglect_test.cpp alert_manager_test.cpp attention_test.cpp
          journal_test.cpp journal_compat_test.cpp service_test.cpp docs_test.cpp tick_sequencer_test.cpp
          hold_off_test.cpp input_backlog_test.cpp
  LINK intervention_core usar_test_support)

usar_gtest(intervention_config_test SOURCES config_test.cpp LINK usar_profile intervention_config)
