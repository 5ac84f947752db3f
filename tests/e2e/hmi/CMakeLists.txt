# Browser end-to-end tests of the web HMI (issue 8), label e2e: the services started by
# deploy/launch.sh, Debian's headless Chromium driven by playwright-core (from the HMI's
# npm ci in the build tree; never a browser download). Exit 77 = skipped: no chromium, node
# or HMI bundle (and for the job part, no jobs API or demo cell yet). Screenshots: output/.
foreach(part picking job)
  add_test(NAME hmi_e2e_${part}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hmi_e2e.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/output/${part} ${part})
  set_tests_properties(hmi_e2e_${part} PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 240 RUN_SERIAL ON)
endforeach()

# The HMI's pure functions (SSE parser, job request, plain-language outcomes) under node's own
# test runner, no browser; label unit, skipped without node.
add_test(NAME hmi_modules
         COMMAND bash -c "command -v node >/dev/null || { echo 'SKIP: no node'; exit 77; }; exec node --test \"$0\""
                 ${CMAKE_CURRENT_SOURCE_DIR}/modules_test.mjs)
set_tests_properties(hmi_modules PROPERTIES LABELS unit SKIP_RETURN_CODE 77 TIMEOUT 60)
