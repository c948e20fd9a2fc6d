# Layer tests: unit tests (config, recording CSV, tracking buffer) and integration tests that run
# the test app through the real loader with the layer as an implicit layer against the mock.
add_executable(intentbody_test_app test_app.cpp)
target_link_libraries(intentbody_test_app PRIVATE OpenXR::openxr_loader OpenXR::headers)
if(NOT MSVC)
  target_compile_options(intentbody_test_app PRIVATE -Wno-missing-field-initializers)
endif()

set(INTENTBODY_LAYER_SRC ${INTENTBODY_SOURCE_DIR}/layer)
intentbody_add_test(intentbody_layer_app_tests
  SOURCES test_layer_app.cpp app_harness.cpp process.cpp script_check.cpp
  LIBS IntentBody::inference)
target_include_directories(intentbody_layer_app_tests PRIVATE ${INTENTBODY_SOURCE_DIR})
# The app test needs the layer, its manifests, the mock runtime and the test app built.
add_dependencies(intentbody_layer_app_tests XrApiLayer_intentbody intentbody_mock_runtime intentbody_test_app)

intentbody_add_test(intentbody_layer_unit_tests
  SOURCES test_config.cpp test_recording.cpp test_tracking_buffer.cpp process.cpp
          ${INTENTBODY_LAYER_SRC}/config.cpp ${INTENTBODY_LAYER_SRC}/log.cpp ${INTENTBODY_LAYER_SRC}/platform.cpp
          ${INTENTBODY_LAYER_SRC}/recorder.cpp
  LIBS IntentBody::inference Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(intentbody_layer_unit_tests PRIVATE ${INTENTBODY_SOURCE_DIR})
target_compile_definitions(intentbody_layer_unit_tests PRIVATE
  INTENTBODY_DEFAULT_CONFIG="${INTENTBODY_SOURCE_DIR}/manifest/intentbody.json")

intentbody_add_test(intentbody_hello_xr_tests
  SOURCES test_hello_xr.cpp app_harness.cpp process.cpp script_check.cpp
  LIBS IntentBody::inference)
target_include_directories(intentbody_hello_xr_tests PRIVATE ${INTENTBODY_SOURCE_DIR})
add_dependencies(intentbody_hello_xr_tests XrApiLayer_intentbody intentbody_mock_runtime)

intentbody_add_test(intentbody_app_pattern_tests
  SOURCES test_app_patterns.cpp app_harness.cpp process.cpp
  LIBS IntentBody::inference)
target_include_directories(intentbody_app_pattern_tests PRIVATE ${INTENTBODY_SOURCE_DIR})
add_dependencies(intentbody_app_pattern_tests XrApiLayer_intentbody intentbody_mock_runtime intentbody_test_app)

# The layer's code linked in-process (over a fake next layer) to check its per-frame path.
file(GLOB INTENTBODY_LAYER_ALL_SOURCES CONFIGURE_DEPENDS ${INTENTBODY_LAYER_SRC}/*.cpp)
intentbody_add_test(intentbody_layer_hot_path_tests
  SOURCES test_layer_hot_path.cpp process.cpp ${INTENTBODY_LAYER_ALL_SOURCES}
  LIBS IntentBody::inference OpenXR::headers Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(intentbody_layer_hot_path_tests PRIVATE ${INTENTBODY_SOURCE_DIR})
target_compile_definitions(intentbody_layer_hot_path_tests PRIVATE INTENTBODY_DEFAULT_CONFIG="")
if(NOT MSVC)
  target_compile_options(intentbody_layer_hot_path_tests PRIVATE -Wno-missing-field-initializers)
endif()
