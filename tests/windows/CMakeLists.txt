# The Windows check's programs (scripts/check-wine; docs/architecture.md, "Windows").
# intentbody-xr-client: the OpenXR app of the check, built for both sides of the comparison: on
# Linux it links the Khronos loader (the reference run), on Windows loader_role.cpp (the loader's
# role from the registry, or a Khronos openxr_loader.dll with --khronos-loader).
add_executable(intentbody-xr-client xr_client.cpp ${INTENTBODY_SOURCE_DIR}/tools/demo_client/headless_client.cpp)
target_include_directories(intentbody-xr-client PRIVATE ${INTENTBODY_SOURCE_DIR}/tools/demo_client ${INTENTBODY_SOURCE_DIR})
target_link_libraries(intentbody-xr-client PRIVATE IntentBody::estimator IntentBody::xr Threads::Threads)
set_target_properties(intentbody-xr-client PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
if(WIN32)
  target_sources(intentbody-xr-client PRIVATE loader_role.cpp)
  target_link_options(intentbody-xr-client PRIVATE -municode)  # wmain: the command line as UTF-16
  # The Windows branches of layer/platform.cpp and estimator/file_path.cpp, run under Wine.
  add_executable(intentbody-platform-check platform_check.cpp)
  target_link_libraries(intentbody-platform-check PRIVATE intentbody_layer_config Threads::Threads)
  target_link_options(intentbody-platform-check PRIVATE -municode)
  set_target_properties(intentbody-platform-check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
else()
  target_link_libraries(intentbody-xr-client PRIVATE OpenXR::openxr_loader)
endif()
