# Body-tracking endpoints: unit tests of the joint maps and the worker, integration tests through
# the real loader with the mock runtime, and the app-visible cost benchmark.
intentbody_add_test(body_tracking_joint_map_test
  SOURCES joint_map_test.cpp ${INTENTBODY_SOURCE_DIR}/layer/joint_map.cpp
  LIBS IntentBody::inference OpenXR::headers)
target_include_directories(body_tracking_joint_map_test PRIVATE ${INTENTBODY_SOURCE_DIR})

intentbody_add_test(body_tracking_worker_test
  SOURCES estimator_worker_test.cpp heap_counter.cpp ${INTENTBODY_SOURCE_DIR}/layer/estimator_worker.cpp
          ${INTENTBODY_SOURCE_DIR}/layer/joint_map.cpp ${INTENTBODY_SOURCE_DIR}/layer/log.cpp
          ${INTENTBODY_SOURCE_DIR}/layer/platform.cpp
  LIBS IntentBody::inference OpenXR::headers ${CMAKE_DL_LIBS})
target_include_directories(body_tracking_worker_test PRIVATE ${INTENTBODY_SOURCE_DIR})

# A target that runs an app (xr_app.cpp) through the real loader: it needs the layer, its implicit
# manifest and the mock runtime built first.
function(body_tracking_through_loader target)
  target_include_directories(${target} PRIVATE ${INTENTBODY_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(${target} XrApiLayer_intentbody)
  if(EXISTS ${INTENTBODY_SOURCE_DIR}/tests/mock_runtime/CMakeLists.txt)
    add_dependencies(${target} intentbody_mock_runtime)
  endif()
endfunction()

intentbody_add_test(body_tracking_loader_test
  SOURCES loader_test.cpp xr_app.cpp
  LIBS IntentBody::inference OpenXR::headers OpenXR::openxr_loader)
body_tracking_through_loader(body_tracking_loader_test)

# No allocation on the app's thread in the per-frame calls, through the loader, the layer and the
# mock: heap_counter.cpp replaces the C allocator of this executable (and so of every .so in it).
intentbody_add_test(body_tracking_loader_alloc_test
  SOURCES loader_alloc_test.cpp heap_counter.cpp xr_app.cpp
  LIBS IntentBody::inference OpenXR::headers OpenXR::openxr_loader ${CMAKE_DL_LIBS})
body_tracking_through_loader(body_tracking_loader_alloc_test)

# The app-visible cost benchmark (not a test): build/tests/body_tracking/body_tracking_bench
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(body_tracking_bench bench_body_tracking.cpp xr_app.cpp)
  target_link_libraries(body_tracking_bench PRIVATE benchmark::benchmark IntentBody::inference OpenXR::headers
                        OpenXR::openxr_loader)
  target_compile_definitions(body_tracking_bench PRIVATE INTENTBODY_BINARY_DIR="${CMAKE_BINARY_DIR}")
  body_tracking_through_loader(body_tracking_bench)
endif()

