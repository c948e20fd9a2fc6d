# intentbody-demo: a headless OpenXR client (build/tools/intentbody-demo) run by scripts/demo
# through the loader, the layer and the mock runtime.
file(GLOB INTENTBODY_DEMO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(intentbody-demo ${INTENTBODY_DEMO_SOURCES})
target_link_libraries(intentbody-demo PRIVATE IntentBody::estimator IntentBody::xr intentbody_sheet intentbody_view_page
  OpenXR::openxr_loader)
set_target_properties(intentbody-demo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tools)
# body_demo.cpp uses the layer's extension header and the source tree's models/ folder.
target_include_directories(intentbody-demo PRIVATE ${INTENTBODY_SOURCE_DIR})
target_compile_definitions(intentbody-demo PRIVATE INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}")
