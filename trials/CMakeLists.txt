# Trials: measurements against ground truth (metrics only read rt/usar/truth/*).
# trials_core is plain C++ (scoring, drivers); usar_alert_score runs it over DDS.
usar_core_library(trials_core
  SOURCES core/alert_score.cpp
  DEPENDS usar_common_core)

add_executable(usar_alert_score node/alert_score_main.cpp)
target_link_libraries(usar_alert_score PRIVATE trials_core usar_node)
usar_warnings(usar_alert_score)

if(BUILD_TESTING)
  usar_gtest(trials_alert_score_test SOURCES tests/alert_score_test.cpp LINK trials_core)
endif()
