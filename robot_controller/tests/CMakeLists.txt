# Controller tests: the core without DDS (formulas, invariants, closed loops
# against a toy world), the YAML of behaviour sets, and the node over DDS.
usar_gtest(controller_closed_loop_test SOURCES closed_loop_test.cpp LINK controller_core)
