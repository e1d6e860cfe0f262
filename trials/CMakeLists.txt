# Trials (thesis chapter 5): the simulated operator, ground-truth metrics,
# alert scoring and the study runner. trials_core is plain C++ (planner,
# operator model, metrics, alert scoring, study plan, aggregation, report);
# metrics only read rt/usar/truth/*.
usar_core_library(trials_core
  SOURCES core/planner.cpp core/operator_model.cpp core/metrics.cpp core/alert_score.cpp core/study.cpp
          core/report.cpp core/trial_layer.cpp core/operator_console.cpp core/sample_schedule.cpp core/study_run.cpp
          core/trial_system.cpp core/trial_security.cpp core/world_choice.cpp core/alert_report.cpp core/findings.cpp core/wilcoxon.cpp core/sample_stats.cpp core/operator_load.cpp core/view_digest.cpp
  DEPENDS usar_common_core bridge_core sim_core usar_lockstep_core)

add_library(trials_config STATIC config/trials_yaml.cpp)
target_include_directories(trials_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(trials_config PUBLIC trials_core usar_yaml)
usar_warnings(trials_config)

add_executable(usar_alert_score node/alert_score_main.cpp)
target_link_libraries(usar_alert_score PRIVATE trials_core usar_node usar_dds)
usar_warnings(usar_alert_score)

# The simulated operator: its own program, reading only what the console shows.
add_executable(usar_operator node/operator_main.cpp node/operator_node.cpp node/operator_inputs.cpp
               node/operator_commands.cpp)
target_link_libraries(usar_operator PRIVATE trials_config bridge_convert usar_node usar_lockstep_node)
usar_warnings(usar_operator)

# The study runner.
add_executable(usar_trials node/trials_main.cpp node/study_runner.cpp node/trial_runner.cpp node/trial_processes.cpp)
target_link_libraries(usar_trials PRIVATE trials_config sim_config usar_dds usar_node usar_process usar_lockstep_core)
target_compile_definitions(usar_trials PRIVATE USAR_TRIALS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config"
                                               USAR_SECURITY_SCRIPT="${CMAKE_SOURCE_DIR}/system/security/usar-security")
usar_warnings(usar_trials)
install(TARGETS usar_operator usar_trials RUNTIME DESTINATION bin)
install(DIRECTORY config/ DESTINATION share/usar/trials FILES_MATCHING PATTERN "*.yaml")

if(BUILD_TESTING)
  usar_gtest(trials_core_test SOURCES tests/planner_test.cpp tests/operator_test.cpp tests/metrics_test.cpp
             tests/alert_score_test.cpp tests/study_test.cpp tests/operator_console_test.cpp tests/study_run_test.cpp
             tests/wilcoxon_test.cpp tests/operator_loop_test.cpp tests/searched_equality_test.cpp
             tests/operator_load_test.cpp tests/trial_security_test.cpp
             LINK trials_core trials_config)
endif()
if(BUILD_TESTING)
  target_compile_definitions(trials_core_test PRIVATE USAR_TRIALS_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  # The per-trial profile layer against the system's profile loader.
  usar_gtest(trials_layer_test SOURCES tests/trial_layer_test.cpp LINK trials_config usar_profile)
  # An early stop of a trial ends its services with code 0, not by SIGTERM (the stop signals
  # blocked until each service's handlers are installed, as the launcher starts them).
  usar_gtest(trials_processes_test SOURCES tests/trial_processes_test.cpp node/trial_processes.cpp
             LINK trials_core usar_process TIMEOUT 120)
  target_compile_definitions(trials_processes_test PRIVATE USAR_PROBE_DIR="${CMAKE_BINARY_DIR}/tests")
  add_dependencies(trials_processes_test launcher_signal_probe)
  target_compile_definitions(trials_layer_test PRIVATE
                             USAR_TEST_WORLD_FILE="${CMAKE_SOURCE_DIR}/intervention/tests/data/corner_world.yaml")
endif()
