# usar_launch: starts a profile's services as processes (see launcher/main.cpp).
add_library(launcher_lib STATIC process_plan.cpp supervisor.cpp monitor.cpp compose.cpp mission.cpp)
target_include_directories(launcher_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(launcher_lib PUBLIC usar_profile usar_dds usar_node usar_process)
usar_warnings(launcher_lib)

add_executable(usar_launch main.cpp)
target_link_libraries(usar_launch PRIVATE launcher_lib)
usar_warnings(usar_launch)
