# usar_bench_help_test: `./usar bench fleet --help` never builds. In a tree without a build it
# prints the bench lines of the usage and exits 0, and the build folder stays absent (before the
# fix it ran `./usar setup`: apt-get update and a full build). The control case: with the real
# build tree it prints the built bench's own options.
set(empty "${WORK}/usar_help_no_build")
file(REMOVE_RECURSE "${empty}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env USAR_BUILD_DIR=${empty}/build ${USAR} bench fleet --robots 3 --help
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 20)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "./usar bench fleet --help without a build exited with '${rc}': ${out}${err}")
endif()
if(EXISTS "${empty}")
  message(FATAL_ERROR "./usar bench fleet --help without a build created ${empty}: it configured or built")
endif()
if("${out}${err}" MATCHES "setup|apt-get|building")
  message(FATAL_ERROR "./usar bench fleet --help without a build set up or built:\n${out}${err}")
endif()
if(NOT out MATCHES "bench fleet --robots N")
  message(FATAL_ERROR "./usar bench fleet --help without a build did not print the bench usage:\n${out}${err}")
endif()
# Control: with a build, the bench's own help (its options), still exit 0.
execute_process(COMMAND ${CMAKE_COMMAND} -E env USAR_BUILD_DIR=${BUILD} ${USAR} bench fleet -h
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc TIMEOUT 20)
if(NOT rc EQUAL 0 OR NOT out MATCHES "--startup-timeout S")
  message(FATAL_ERROR "./usar bench fleet -h with a build: exit '${rc}', expected the bench's options:\n${out}${err}")
endif()
