# Robot controller: schema-based autonomy, teleoperation and the mediator
# (controller_core, no middleware), its profile section (controller_config) and
# the DDS node (usar_controller), which can host many robots in one process.
usar_core_library(controller_core
  SOURCES core/schema_types.cpp core/drive.cpp core/controller.cpp core/schemas/motor_schema.cpp
  DEPENDS usar_common_core)

add_library(controller_config STATIC config/controller_config_yaml.cpp)
target_include_directories(controller_config PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(controller_config PUBLIC usar_yaml controller_core)
usar_warnings(controller_config)

add_library(controller_node STATIC node/controller_node.cpp node/controller_convert.cpp)
target_link_libraries(controller_node PUBLIC controller_core usar_node)
usar_warnings(controller_node)

add_executable(usar_controller node/main.cpp)
target_link_libraries(usar_controller PRIVATE controller_node)
usar_warnings(usar_controller)
