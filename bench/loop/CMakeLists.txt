# `./usar bench loop`: sensor frame written -> its velocity command read, at the sim (real usar_sim
# and usar_controller processes), against a raw Fast DDS ping-pong of the same sizes and QoS and
# Cyclone's ddsperf (docs/performance.md). It spans the sim, the controller (its Wake, for the
# ping-pong's thread-hop echo) and the launcher's process plan.
add_executable(loop loop_main.cpp)
target_link_libraries(loop PRIVATE bench_support launcher_lib sim_core usar_profile usar_dds usar_node usar_process
                                   Threads::Threads)
set_target_properties(loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bench)
usar_warnings(loop)
add_dependencies(loop usar_sim usar_controller)
if(BUILD_TESTING)
  # The tool works and its result line parses (loop_smoke.cmake); no timing is asserted.
  usar_test(NAME sim_loop_bench_smoke
            COMMAND ${CMAKE_COMMAND} -DLOOP=$<TARGET_FILE:loop> -P ${CMAKE_CURRENT_SOURCE_DIR}/loop_smoke.cmake
            DDS TIMEOUT 180 LABELS bench-smoke)
endif()
