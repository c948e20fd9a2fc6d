# The `intentbody` command's calibrate (and its --guide: guide_test.cpp), view and doctor (against the build tree's layer and mock): motion/calibration in process, the command
# itself run as a child process (tests/support/process.h), the layer's config parser reading what
# calibrate wrote.
intentbody_add_test(tools_tests
  SOURCES calibration_test.cpp view_test.cpp cli_options_test.cpp doctor_test.cpp viewer_browser_test.cpp guide_test.cpp
          ${INTENTBODY_LAYER_SRC}/config.cpp ${INTENTBODY_LAYER_SRC}/log.cpp ${INTENTBODY_LAYER_SRC}/platform.cpp
  LIBS IntentBody::motion intentbody_sheet intentbody_view_page intentbody_guide intentbody_test_process ${CMAKE_DL_LIBS})
target_compile_definitions(tools_tests PRIVATE INTENTBODY_CLI="$<TARGET_FILE:intentbody>")
add_dependencies(tools_tests intentbody)
if(TARGET XrApiLayer_intentbody AND TARGET intentbody_mock_runtime)  # doctor_test.cpp runs both
  add_dependencies(tools_tests XrApiLayer_intentbody intentbody_mock_runtime)
endif()
