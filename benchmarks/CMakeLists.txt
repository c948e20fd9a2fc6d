file(GLOB INTENTBODY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(INTENTBODY_BENCH_SOURCES)
  # bench_worker_latency.cpp runs the layer's estimator worker, compiled here from its sources.
  set(INTENTBODY_BENCH_LAYER_SOURCES estimator_worker.cpp joint_map.cpp log.cpp platform.cpp)
  list(TRANSFORM INTENTBODY_BENCH_LAYER_SOURCES PREPEND ${INTENTBODY_SOURCE_DIR}/layer/)
  add_executable(intentbody_bench ${INTENTBODY_BENCH_SOURCES} ${INTENTBODY_BENCH_LAYER_SOURCES})
  target_link_libraries(intentbody_bench PRIVATE IntentBody::estimator IntentBody::training IntentBody::xr benchmark::benchmark OpenXR::openxr_loader ${CMAKE_DL_LIBS})
  if(TARGET XrApiLayer_intentbody AND TARGET intentbody_mock_runtime)  # bench_layer_overhead.cpp runs both
    add_dependencies(intentbody_bench XrApiLayer_intentbody intentbody_mock_runtime)
  endif()
  target_compile_definitions(intentbody_bench PRIVATE INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}"
    INTENTBODY_BINARY_DIR="${CMAKE_BINARY_DIR}")
endif()
