# usar_lockstep_core: the lockstep protocol's generic pieces (plain C++, no DDS): the sim's
# barrier and operator gate, progress gates, tick ordering, the registry's tick delay, tick
# sequencing, view completeness and whole-tick assembly (protocol.h says how they fit).
usar_core_library(usar_lockstep_core
  SOURCES view_completeness.cpp tick_digest.cpp
  DEPENDS usar_common_core)

# usar_lockstep_node: the DDS plumbing the nodes share (the progress and ready topics; the sim's
# waiting on live peers and the intervention service's release rule: LiveBarrier, LiveRelease).
add_library(usar_lockstep_node STATIC node/ready_topic.cpp node/live_barrier.cpp)
target_link_libraries(usar_lockstep_node PUBLIC usar_lockstep_core usar_dds)
usar_warnings(usar_lockstep_node)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# usar_lockstep_diff: where two runs' per-tick digests (sim.clock.lockstep_digest_dir) first differ.
add_executable(usar_lockstep_diff tools/usar_lockstep_diff.cpp)
target_link_libraries(usar_lockstep_diff PRIVATE usar_lockstep_core)
usar_warnings(usar_lockstep_diff)
install(TARGETS usar_lockstep_diff RUNTIME DESTINATION bin)
