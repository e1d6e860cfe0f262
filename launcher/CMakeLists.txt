# usar_launch: starts a profile's services as processes and supervises them
# (see launcher/main.cpp); the restart policy and the live display are a core without middleware.
usar_core_library(launcher_core SOURCES core/restart_policy.cpp core/fleet_display.cpp)

add_library(launcher_lib STATIC process_plan.cpp supervisor.cpp supervision.cpp service_topic.cpp monitor.cpp
            live_display.cpp compose.cpp mission.cpp)
target_include_directories(launcher_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(launcher_lib PUBLIC launcher_core usar_profile usar_dds usar_node usar_process)
usar_warnings(launcher_lib)

add_executable(usar_launch main.cpp)
target_link_libraries(usar_launch PRIVATE launcher_lib)
usar_warnings(usar_launch)

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
