# The `intentbody` command's calibrate and view: inference/calibration in process, the command
# itself run as a child process (tests/layer/process.h), the layer's config parser reading what
# calibrate wrote.
set(INTENTBODY_LAYER_SRC ${INTENTBODY_SOURCE_DIR}/layer)
intentbody_add_test(tools_tests
  SOURCES calibration_test.cpp view_test.cpp cli_options_test.cpp ${INTENTBODY_SOURCE_DIR}/tests/layer/process.cpp
          ${INTENTBODY_LAYER_SRC}/config.cpp ${INTENTBODY_LAYER_SRC}/log.cpp ${INTENTBODY_LAYER_SRC}/platform.cpp
  LIBS IntentBody::inference intentbody_sheet ${CMAKE_DL_LIBS})
target_include_directories(tools_tests PRIVATE ${INTENTBODY_SOURCE_DIR})
target_compile_definitions(tools_tests PRIVATE INTENTBODY_CLI="$<TARGET_FILE:intentbody>")
add_dependencies(tools_tests intentbody)
