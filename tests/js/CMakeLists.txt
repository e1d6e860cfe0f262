# JavaScript tests against the running system, with the packages operators'
# tools use (@foxglove/ws-protocol, @foxglove/omgidl-serialization, playwright-core).
function(usar_js_test name script)
  cmake_parse_arguments(ARG "" "TIMEOUT" "" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 180)
  endif()
  usar_test(NAME ${name} COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/${script}
            DDS TIMEOUT ${ARG_TIMEOUT} LABELS js ENVIRONMENT "NODE_PATH=${USAR_JS_DIR}/node_modules")
endfunction()

usar_js_test(js_foxglove_client_test foxglove_client_test.cjs TIMEOUT 180)
# Operators authenticated at the bridge (issue 18): tokens on the WebSocket and HTTP, the
# claimed operator id, the login in the browser, no token in the log.
usar_js_test(js_bridge_auth_test bridge_auth_test.cjs TIMEOUT 120)
usar_js_test(js_bridge_tls_test bridge_tls_test.cjs TIMEOUT 120)
# The launcher's service states through the bridge: a killed controller is "restarting" for a Foxglove client.
usar_js_test(js_launcher_services_test launcher_services_test.cjs TIMEOUT 120)

# The operator console (hmi_bridge/web): its plain logic in node; the page in
# headless Chromium against a scripted bridge (every input -> its command, every
# channel -> its drawing), at 100 robots (frame-time measurement), and against
# the running system (sim, controllers, intervention, bridge).
usar_js_test(js_console_units_test console_units_test.cjs TIMEOUT 60)
usar_js_test(js_console_ui_test console_ui_test.cjs TIMEOUT 180)
usar_js_test(js_console_e2e_test console_e2e_test.cjs TIMEOUT 300)
usar_js_test(js_console_scale_test console_scale_test.cjs TIMEOUT 180)

# Multi-host deployment in network namespaces (root only; ctest reports it skipped otherwise).
usar_js_test(js_netns_deployment_test netns_test.cjs TIMEOUT 400)
set_tests_properties(js_netns_deployment_test PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
