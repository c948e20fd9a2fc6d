include(GoogleTest)

# Tests mirror the source folders (tests/estimator/ tests estimator/, ...); tests/support/ holds
# the harness code they share (child processes, the test app, loader fixtures, allocation
# counting). Test files are named *_test.cpp.
#
# Where the sources, the build and ../shared are, for a test or a support library.
function(intentbody_test_paths target)
  target_include_directories(${target} PRIVATE ${INTENTBODY_SOURCE_DIR} ${INTENTBODY_SOURCE_DIR}/tests)
  target_compile_definitions(${target} PRIVATE
    INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}"
    INTENTBODY_BINARY_DIR="${CMAKE_BINARY_DIR}"
    INTENTBODY_SHARED_DIR="${INTENTBODY_SOURCE_DIR}/../shared")
endfunction()

# One helper adds a GoogleTest target: intentbody_add_test(NAME SOURCES... [LIBS ...])
function(intentbody_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${T_LIBS})
  intentbody_test_paths(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

set(INTENTBODY_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support)
set(INTENTBODY_LAYER_SRC ${INTENTBODY_SOURCE_DIR}/layer)

# Every area has its own folder with its own CMakeLists.txt.
foreach(area support estimator motion training evaluation layer tools mock_runtime layout package)
  add_subdirectory(${area})
endforeach()
