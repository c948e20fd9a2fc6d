# libFuzzer targets (INTENTBODY_FUZZ=ON, clang; scripts/fuzz builds and runs them). Each
# fuzz_<name>.cpp feeds the bytes to the project's own reader; the libraries they link were built
# with the coverage instrumentation and ASan + UBSan (the top-level CMakeLists.txt).
# intentbody_fuzz builds them all, and the model seeds (fuzz_seed_model writes them at build time).
add_custom_target(intentbody_fuzz)

# intentbody_add_fuzzer(NAME SOURCES... [LIBS ...]): fuzz_NAME from the sources, linked with libFuzzer.
function(intentbody_add_fuzzer name)
  cmake_parse_arguments(F "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${INTENTBODY_SOURCE_DIR} ${INTENTBODY_SOURCE_DIR}/tests)
  target_compile_definitions(fuzz_${name} PRIVATE INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}")
  add_dependencies(intentbody_fuzz fuzz_${name})
endfunction()

set(INTENTBODY_LAYER_SRC ${INTENTBODY_SOURCE_DIR}/layer)
intentbody_add_fuzzer(config SOURCES fuzz_config.cpp ${INTENTBODY_LAYER_SRC}/config.cpp
                      ${INTENTBODY_LAYER_SRC}/log.cpp ${INTENTBODY_LAYER_SRC}/platform.cpp
                      LIBS IntentBody::estimator IntentBody::xr ${CMAKE_DL_LIBS})
intentbody_add_fuzzer(model SOURCES fuzz_model.cpp LIBS IntentBody::training)
intentbody_add_fuzzer(bvh SOURCES fuzz_bvh.cpp LIBS IntentBody::motion)
intentbody_add_fuzzer(asf_amc SOURCES fuzz_asf_amc.cpp LIBS IntentBody::motion)
intentbody_add_fuzzer(recording SOURCES fuzz_recording.cpp LIBS IntentBody::estimator)
intentbody_add_fuzzer(train_config SOURCES fuzz_train_config.cpp LIBS IntentBody::training)

# The layer's entry points in process over the mock runtime, both compiled in (no loader): the
# fuzzer negotiates with each itself, as the loader would (fuzz_layer.cpp).
file(GLOB INTENTBODY_FUZZ_LAYER_SOURCES CONFIGURE_DEPENDS ${INTENTBODY_LAYER_SRC}/*.cpp)
file(GLOB INTENTBODY_FUZZ_MOCK_SOURCES CONFIGURE_DEPENDS ${INTENTBODY_SOURCE_DIR}/tests/mock_runtime/*.cpp)
intentbody_add_fuzzer(layer SOURCES fuzz_layer.cpp ${INTENTBODY_FUZZ_LAYER_SOURCES} ${INTENTBODY_FUZZ_MOCK_SOURCES}
                      LIBS IntentBody::training IntentBody::xr Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(fuzz_layer PRIVATE ${INTENTBODY_SOURCE_DIR}/tests/mock_runtime)
target_compile_definitions(fuzz_layer PRIVATE INTENTBODY_DEFAULT_CONFIG="")

# Seeds that are made, not committed: a tiny model and an adaptation of it (fuzz_seed_model.cpp),
# written into corpus/model/ of the build folder, where scripts/fuzz adds them to the model corpus.
add_executable(fuzz_seed_model fuzz_seed_model.cpp)
target_link_libraries(fuzz_seed_model PRIVATE IntentBody::training)
target_include_directories(fuzz_seed_model PRIVATE ${INTENTBODY_SOURCE_DIR})
set(INTENTBODY_FUZZ_MODEL_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/corpus/model)
add_custom_command(OUTPUT ${INTENTBODY_FUZZ_MODEL_SEEDS}/tiny.safetensors
                   COMMAND fuzz_seed_model ${INTENTBODY_FUZZ_MODEL_SEEDS}
                   DEPENDS fuzz_seed_model VERBATIM)
add_custom_target(intentbody_fuzz_seeds DEPENDS ${INTENTBODY_FUZZ_MODEL_SEEDS}/tiny.safetensors)
add_dependencies(intentbody_fuzz intentbody_fuzz_seeds)
