# The lockstep protocol's pieces, without DDS.
usar_gtest(lockstep_core_test
  SOURCES gates_test.cpp ordering_test.cpp peer_wait_test.cpp tick_sequencer_test.cpp view_completeness_test.cpp tick_digest_test.cpp
  LINK usar_lockstep_core)
