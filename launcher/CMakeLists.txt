# usar_launch: starts a profile's services as processes and supervises them
# (see launcher/main.cpp); the restart policy and the live display are a core without middleware.
usar_core_library(launcher_core SOURCES core/restart_policy.cpp core/fleet_display.cpp)

add_library(launcher_lib STATIC process_plan.cpp supervisor.cpp supervision.cpp service_topic.cpp monitor.cpp
            live_display.cpp compose.cpp mission.cpp thread_dump.cpp)
target_include_directories(launcher_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(launcher_lib PUBLIC launcher_core usar_profile usar_dds usar_node usar_process)
usar_warnings(launcher_lib)

add_executable(usar_launch main.cpp)
target_link_libraries(usar_launch PRIVATE launcher_lib)
usar_warnings(usar_launch)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# Fault injection (issue 21, item 5): the checks as a core, `usar_faults` the run (./usar faults).
usar_core_library(faults_core SOURCES faults/core/fault_checks.cpp DEPENDS usar_common_core)
find_package(Boost 1.74 REQUIRED)
if(BUILD_TESTING)  # like usar_soak, its operator is the tests' ScriptedOperator (tests/support)
  add_executable(usar_faults faults/usar_faults.cpp)
  target_link_libraries(usar_faults PRIVATE faults_core usar_scripted_operator bench_support usar_profile usar_dds
                        usar_process Boost::boost nlohmann_json::nlohmann_json Threads::Threads)
  usar_warnings(usar_faults)
endif()
