# Layer tests. Unit tests compile the layer sources they test (config, recorder, joint map, the
# estimator worker, the tracking buffer); integration tests run apps through the real loader with
# the layer found as an implicit layer, against the mock runtime.

intentbody_add_test(layer_unit_tests
  SOURCES config_test.cpp recording_test.cpp tracking_buffer_test.cpp ${INTENTBODY_TEST_SUPPORT}/heap_counter.cpp
          ${INTENTBODY_LAYER_SRC}/config.cpp ${INTENTBODY_LAYER_SRC}/log.cpp ${INTENTBODY_LAYER_SRC}/platform.cpp
          ${INTENTBODY_LAYER_SRC}/recorder.cpp
  LIBS IntentBody::estimator IntentBody::xr intentbody_test_process Threads::Threads ${CMAKE_DL_LIBS}
  LABELS threads)  # the tracking buffer's readers, the recorder's thread
target_compile_definitions(layer_unit_tests PRIVATE
  INTENTBODY_DEFAULT_CONFIG="${INTENTBODY_SOURCE_DIR}/manifest/intentbody.json"
  INTENTBODY_SOURCE_MODELS="${INTENTBODY_SOURCE_DIR}/models")

intentbody_add_test(layer_joint_map_tests
  SOURCES joint_map_test.cpp ${INTENTBODY_LAYER_SRC}/joint_map.cpp
  LIBS IntentBody::estimator IntentBody::xr)

intentbody_add_test(layer_worker_tests
  SOURCES estimator_worker_test.cpp ${INTENTBODY_TEST_SUPPORT}/heap_counter.cpp
          ${INTENTBODY_LAYER_SRC}/estimator_worker.cpp ${INTENTBODY_LAYER_SRC}/joint_map.cpp
          ${INTENTBODY_LAYER_SRC}/log.cpp ${INTENTBODY_LAYER_SRC}/platform.cpp
  LIBS IntentBody::estimator IntentBody::training IntentBody::xr ${CMAKE_DL_LIBS}
  LABELS threads)  # the worker's thread, locate() from app threads

# The layer's entry points called in process with hand-built loader structs (no loader).
file(GLOB INTENTBODY_LAYER_ALL_SOURCES CONFIGURE_DEPENDS ${INTENTBODY_LAYER_SRC}/*.cpp)
intentbody_add_test(layer_hot_path_tests
  SOURCES layer_hot_path_test.cpp ${INTENTBODY_TEST_SUPPORT}/heap_counter.cpp ${INTENTBODY_LAYER_ALL_SOURCES}
  LIBS IntentBody::estimator IntentBody::training IntentBody::xr intentbody_test_process Threads::Threads ${CMAKE_DL_LIBS}
  LABELS threads)  # xrWaitFrame and xrSyncActions on two threads
target_compile_definitions(layer_hot_path_tests PRIVATE INTENTBODY_DEFAULT_CONFIG="")
# The same, four app threads at once for INTENTBODY_STRESS_SECONDS (threads_test.cpp).
intentbody_add_test(layer_threads_tests
  SOURCES threads_test.cpp ${INTENTBODY_LAYER_ALL_SOURCES}
  LIBS IntentBody::estimator IntentBody::training IntentBody::xr intentbody_test_process Threads::Threads ${CMAKE_DL_LIBS}
  LABELS threads)
target_compile_definitions(layer_threads_tests PRIVATE INTENTBODY_DEFAULT_CONFIG="")

# Through the real loader, in process: body tracking, its allocations, runtime faults.
function(layer_through_loader target)
  add_dependencies(${target} XrApiLayer_intentbody intentbody_mock_runtime)
endfunction()
intentbody_add_test(layer_loader_tests
  SOURCES loader_test.cpp
  LIBS intentbody_test_xr_app
  LABELS threads)  # trackers located from two threads, create/destroy churn with workers
layer_through_loader(layer_loader_tests)
intentbody_add_test(layer_loader_alloc_tests
  SOURCES loader_alloc_test.cpp ${INTENTBODY_TEST_SUPPORT}/heap_counter.cpp
  LIBS intentbody_test_xr_app ${CMAKE_DL_LIBS})
layer_through_loader(layer_loader_alloc_tests)
# Through the real loader, in process: the mock runtime failing on command (config "faults").
intentbody_add_test(layer_fault_tests
  SOURCES fault_test.cpp
  LIBS intentbody_test_xr_app)
layer_through_loader(layer_fault_tests)

# Through the real loader, as child processes: the test app, hello_xr, app patterns.
foreach(t layer_app hello_xr app_patterns)
  intentbody_add_test(layer_${t}_tests SOURCES ${t}_test.cpp LIBS intentbody_test_app_harness)
  add_dependencies(layer_${t}_tests XrApiLayer_intentbody intentbody_mock_runtime intentbody_test_app)
endforeach()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(body_tracking_bench bench_body_tracking.cpp)
  target_link_libraries(body_tracking_bench PRIVATE benchmark::benchmark intentbody_test_xr_app)
  target_compile_definitions(body_tracking_bench PRIVATE INTENTBODY_BINARY_DIR="${CMAKE_BINARY_DIR}")
  layer_through_loader(body_tracking_bench)
endif()

# What is installed (the layer library, the intentbody command) holds AVX instructions only in the
# kernels picked at run time (a portable INTENTBODY_ARCH; a "native" build may use anything anywhere).
if(CMAKE_OBJDUMP AND NOT INTENTBODY_ARCH STREQUAL "native" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_test(NAME layer_portable_binary
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_portable_binary.sh ${CMAKE_OBJDUMP} $<TARGET_FILE:XrApiLayer_intentbody>)
  add_test(NAME tools_portable_binary
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_portable_binary.sh ${CMAKE_OBJDUMP} $<TARGET_FILE:intentbody>)
endif()
