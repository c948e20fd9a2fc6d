# Harness code shared by the tests. heap_counter.cpp is not here: it replaces the C allocator of
# the whole process, so each test that counts allocations lists it among its own sources.

# Child processes (the CLI, the test app, scripts) with their output and exit status.
add_library(intentbody_test_process STATIC process.cpp)
target_include_directories(intentbody_test_process PUBLIC ${INTENTBODY_SOURCE_DIR}/tests)

# The test app run through the real loader, its recording checks and the script harness.
add_library(intentbody_test_app_harness STATIC app_harness.cpp script_check.cpp)
target_link_libraries(intentbody_test_app_harness PUBLIC intentbody_test_process IntentBody::estimator)
# An app the project does not build run under an ASan build gets the ASan runtime preloaded
# (app_harness.cpp): GCC's own, the one the project's binaries are linked with.
if(INTENTBODY_SANITIZER STREQUAL "address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE INTENTBODY_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
  target_compile_definitions(intentbody_test_app_harness PRIVATE INTENTBODY_ASAN_RUNTIME="${INTENTBODY_ASAN_RUNTIME}")
endif()

# In-process OpenXR app helpers for the loader tests and their benchmark.
add_library(intentbody_test_xr_app STATIC xr_app.cpp)
target_include_directories(intentbody_test_xr_app PUBLIC ${INTENTBODY_SOURCE_DIR}/tests)
target_link_libraries(intentbody_test_xr_app PUBLIC IntentBody::training IntentBody::xr OpenXR::openxr_loader)

# A minimal OpenXR app (a child process of the layer app tests).
add_executable(intentbody_test_app test_app.cpp)
target_link_libraries(intentbody_test_app PRIVATE OpenXR::openxr_loader OpenXR::headers)

foreach(t intentbody_test_process intentbody_test_app_harness intentbody_test_xr_app intentbody_test_app)
  intentbody_test_paths(${t})
endforeach()
