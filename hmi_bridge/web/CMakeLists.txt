# The operator console (static files served by the bridge) and the JavaScript
# used by the protocol and browser tests, installed into the build tree with
# `npm ci` from the committed package-lock.json (npm's registry is the only
# network this needs; the running system needs none).
find_program(NODE_EXECUTABLE node)
find_program(NPM_EXECUTABLE npm)
if(NOT NODE_EXECUTABLE OR NOT NPM_EXECUTABLE)
  message(FATAL_ERROR "Node.js and npm are needed to build the operator console; run ./usar setup (it installs them)")
endif()

set(USAR_JS_DIR ${CMAKE_BINARY_DIR}/js CACHE INTERNAL "node_modules of the console and the JS tests")
file(MAKE_DIRECTORY ${USAR_JS_DIR})
set(npm_stamp ${USAR_JS_DIR}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${USAR_JS_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${USAR_JS_DIR}
  COMMAND ${NPM_EXECUTABLE} ci --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${USAR_JS_DIR}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
  COMMENT "npm ci: console and JS test dependencies"
  VERBATIM)
add_custom_target(usar_npm ALL DEPENDS ${npm_stamp})
