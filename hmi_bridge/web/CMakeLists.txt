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

# The console itself: ES modules in src/ bundled with esbuild into
# ${CMAKE_BINARY_DIR}/web (the bridge's default web root), part of ALL, so
# `./usar run` serves it with no build server and no network.
set(console_sources
  src/index.html src/login.html src/styles.css src/main.js
  src/core/cdr_peek.js src/core/commands.js src/core/enums.js src/core/geometry.js src/core/models.js
  src/core/occupancy.js src/core/searched.js src/core/store.js src/core/view.js
  src/net/connection.js
  src/ui/alerts_panel.js src/ui/behaviour_panel.js src/ui/charts_panel.js src/ui/command_log.js
  src/ui/control_panel.js src/ui/dom.js src/ui/joystick_pad.js src/ui/keyboard.js src/ui/map_layers.js
  src/ui/map_panel.js src/ui/robot_tabs.js src/ui/scheduler.js src/ui/sound.js src/ui/status_bar.js
  src/ui/virtual_list.js src/ui/vision_panel.js)
list(TRANSFORM console_sources PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set(USAR_WEB_DIR ${CMAKE_BINARY_DIR}/web CACHE INTERNAL "The operator console as served by the bridge")
set(console_outputs ${USAR_WEB_DIR}/index.html ${USAR_WEB_DIR}/login.html ${USAR_WEB_DIR}/app.js ${USAR_WEB_DIR}/app.css)
add_custom_command(
  OUTPUT ${console_outputs}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${USAR_JS_DIR}/node_modules
          ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/build.cjs --src ${CMAKE_CURRENT_SOURCE_DIR}/src
          --out ${USAR_WEB_DIR} --declared ${console_sources}
  DEPENDS ${console_sources} ${CMAKE_CURRENT_SOURCE_DIR}/build.cjs ${npm_stamp}
  COMMENT "Bundling the operator console (esbuild)"
  VERBATIM)
add_custom_target(usar_console ALL DEPENDS ${console_outputs})
add_dependencies(usar_console usar_npm)
