# The soak (issue 21, item 6): `./usar soak` runs usar_soak; its verdict rules are a plain
# library tested alone; a 3-robot, 40-s run in ctest checks the tool end to end.
add_library(usar_soak_report STATIC soak_report.cpp)
target_include_directories(usar_soak_report PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(usar_soak_report PUBLIC launcher_core)
target_compile_features(usar_soak_report PUBLIC cxx_std_17)
usar_warnings(usar_soak_report)

add_executable(usar_soak soak_main.cpp)
target_link_libraries(usar_soak PRIVATE usar_soak_report usar_scripted_operator bench_support usar_node usar_profile usar_dds usar_process)
set_target_properties(usar_soak PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
usar_warnings(usar_soak)

usar_gtest(soak_report_test SOURCES soak_report_test.cpp LINK usar_soak_report)

usar_gtest(soak_short_test SOURCES soak_short_test.cpp LINK usar_soak_report usar_test_support DDS TIMEOUT 180)
add_dependencies(soak_short_test usar_soak ${USAR_SERVICE_TARGETS})

usar_gtest(soak_interrupt_test SOURCES soak_interrupt_test.cpp LINK usar_test_support DDS TIMEOUT 240)
add_dependencies(soak_interrupt_test usar_soak ${USAR_SERVICE_TARGETS})
