# The folders' dependency rules (docs/architecture.md, "Parts"): a test that fails when estimator/
# or layer/ (or any library folder) includes a folder it must not, or the layer links a project
# library other than the estimator.
add_test(NAME layout_check COMMAND ${CMAKE_COMMAND}
  -DSOURCE_DIR=${INTENTBODY_SOURCE_DIR}
  "-DLAYER_LINKS=$<TARGET_PROPERTY:XrApiLayer_intentbody,LINK_LIBRARIES>"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layout.cmake)
