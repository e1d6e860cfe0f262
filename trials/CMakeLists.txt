# Trials (thesis chapter 5): the simulated operator, ground-truth metrics and
# the study runner. trials_core is plain C++ (planner, operator model, metrics).
usar_core_library(trials_core
  SOURCES core/planner.cpp core/operator_model.cpp core/metrics.cpp
  DEPENDS usar_common_core bridge_core sim_core)

if(BUILD_TESTING)
  usar_gtest(trials_core_test SOURCES tests/planner_test.cpp tests/operator_test.cpp tests/metrics_test.cpp
             LINK trials_core)
endif()
