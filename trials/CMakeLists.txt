# Trials (thesis chapter 5): the simulated operator, ground-truth metrics,
# alert scoring and the study runner. trials_core is plain C++ (planner,
# operator model, metrics, alert scoring); metrics only read rt/usar/truth/*.
usar_core_library(trials_core
  SOURCES core/planner.cpp core/operator_model.cpp core/metrics.cpp core/alert_score.cpp
  DEPENDS usar_common_core bridge_core sim_core)

add_executable(usar_alert_score node/alert_score_main.cpp)
target_link_libraries(usar_alert_score PRIVATE trials_core usar_node)
usar_warnings(usar_alert_score)

if(BUILD_TESTING)
  usar_gtest(trials_core_test SOURCES tests/planner_test.cpp tests/operator_test.cpp tests/metrics_test.cpp
             tests/alert_score_test.cpp LINK trials_core)
endif()
