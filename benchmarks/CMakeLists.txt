file(GLOB INTENTBODY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(INTENTBODY_BENCH_SOURCES)
  add_executable(intentbody_bench ${INTENTBODY_BENCH_SOURCES})
  target_link_libraries(intentbody_bench PRIVATE IntentBody::inference benchmark::benchmark)
  target_compile_definitions(intentbody_bench PRIVATE INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}"
    INTENTBODY_BINARY_DIR="${CMAKE_BINARY_DIR}")
endif()
