cmake_minimum_required(VERSION 3.22)
project(usar_teleautonomy VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Teleautonomous USAR robot teams over DDS (Wegner 2003 blending control system)")

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(USAR_WERROR "Treat compiler warnings as errors" OFF)
include(CTest)

find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Bullet REQUIRED)
find_package(Threads REQUIRED)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(UsarTargets)

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(sim_service)
add_subdirectory(robot_controller)
add_subdirectory(intervention)
add_subdirectory(hmi_bridge)
add_subdirectory(launcher)
add_subdirectory(trials)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()

# `cmake --install build --prefix /opt/usar`: what the container's runtime stage ships.
install(TARGETS usar_sim usar_controller usar_intervention usar_bridge usar_launch usar_config
        RUNTIME DESTINATION bin)
install(DIRECTORY config/ DESTINATION share/usar/config FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${CMAKE_BINARY_DIR}/web/ DESTINATION share/usar/web OPTIONAL)
install(PROGRAMS docker/usar-entrypoint docker/usar-healthcheck DESTINATION bin)
