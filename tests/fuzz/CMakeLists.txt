# libFuzzer targets (docs/reliability.md, "Fuzzing"). Two roles:
# - in the fuzz build (USAR_FUZZ=ON, clang, configured by tests/fuzz/fuzz.sh into
#   build-fuzz/): the fuzz_* executables, linked against the project's real libraries;
# - in the normal build (BUILD_TESTING): ctest tests that build the fuzz build once
#   (fixture fuzz_build) and run each target for 10 s on its committed seed corpus, with a
#   fixed seed (repeatable: exploration with new seeds is `./usar fuzz`).
set(USAR_FUZZ_TARGETS profile_yaml behaviour_yaml world_yaml operator_json foxglove_frames operator_cdr)

if(USAR_FUZZ)
  set(fuzz_links_profile_yaml usar_profile)
  set(fuzz_links_behaviour_yaml controller_config)
  set(fuzz_links_world_yaml sim_config)
  set(fuzz_links_operator_json bridge_core)
  set(fuzz_links_foxglove_frames bridge_convert)
  set(fuzz_links_operator_cdr bridge_convert)
  # Unity builds (one compiler run per 16 sources) keep a cold fuzz build short; only for the
  # libraries whose files have no clashing file-local names (sim_core's do).
  foreach(lib usar_idl usar_common_core usar_dds controller_core intervention_core bridge_core)
    set_target_properties(${lib} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
  endforeach()
  add_custom_target(usar_fuzz_all)
  foreach(t IN LISTS USAR_FUZZ_TARGETS)
    add_executable(fuzz_${t} targets/${t}_fuzz.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${fuzz_links_${t}})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_compile_definitions(fuzz_${t} PRIVATE USAR_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    usar_warnings(fuzz_${t})
    set_target_properties(fuzz_${t} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_dependencies(usar_fuzz_all fuzz_${t})
  endforeach()
  # Writes the CDR seed corpus (tests/fuzz/corpus/operator_cdr) from the real IDL types.
  add_executable(fuzz_cdr_seeds cdr_seeds.cpp)
  target_link_libraries(fuzz_cdr_seeds PRIVATE bridge_convert)
  usar_warnings(fuzz_cdr_seeds)
  set_target_properties(fuzz_cdr_seeds PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  add_dependencies(usar_fuzz_all fuzz_cdr_seeds)
elseif(BUILD_TESTING)
  set(fuzz_sh ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.sh)
  set(fuzz_dir ${CMAKE_BINARY_DIR}-fuzz)
  usar_test(NAME fuzz_build COMMAND ${fuzz_sh} build --build-dir ${fuzz_dir} TIMEOUT 1800 LABELS fuzz)
  set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP usar_fuzz_build RUN_SERIAL TRUE)
  foreach(t IN LISTS USAR_FUZZ_TARGETS)
    usar_test(NAME fuzz_${t} COMMAND ${fuzz_sh} run --no-build --build-dir ${fuzz_dir} --seconds 10 --seed 1 ${t}
              TIMEOUT 120 LABELS fuzz)
    set_tests_properties(fuzz_${t} PROPERTIES FIXTURES_REQUIRED usar_fuzz_build)
  endforeach()
endif()
