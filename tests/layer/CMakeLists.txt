# Layer tests: unit tests (config, recording CSV, tracking buffer) and integration tests that run
# the test app through the real loader with the layer as an implicit layer against the mock.
add_executable(intentbody_test_app test_app.cpp)
target_link_libraries(intentbody_test_app PRIVATE OpenXR::openxr_loader OpenXR::headers)
if(NOT MSVC)
  target_compile_options(intentbody_test_app PRIVATE -Wno-missing-field-initializers)
endif()
