# The studio's end-to-end tests (docs/studio.md): Playwright (npm @playwright/test, installed into
# this folder by `npm ci` on the first run) drives Debian's Chromium against `spatialcot studio`.
add_test(NAME studio_e2e
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run-e2e.sh $<TARGET_FILE:spatialcot>)
set_tests_properties(studio_e2e PROPERTIES
    LABELS "integration;studio"
    TIMEOUT 600
    RUN_SERIAL TRUE
    ENVIRONMENT "STUDIO_OUTPUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/test-results")
