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

# The tests whose code runs on several threads carry the ctest label "threads" (LABELS threads):
# scripts/sanitize thread runs exactly those under ThreadSanitizer (ctest -L threads) and builds
# only this target, which depends on every such test executable.
add_custom_target(intentbody_threads_tests)

# One helper adds a GoogleTest target: intentbody_add_test(NAME SOURCES... [LIBS ...] [LABELS ...])
function(intentbody_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${T_LIBS})
  intentbody_test_paths(${name})
  # A sanitizer makes every test slower (TSan 5-15 times): more time before ctest gives up.
  if(INTENTBODY_SANITIZER)
    set(timeout 900)
  else()
    set(timeout 300)
  endif()
  set(properties TIMEOUT ${timeout})
  if(T_LABELS)
    list(APPEND properties LABELS ${T_LABELS})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  if("threads" IN_LIST T_LABELS)
    add_dependencies(intentbody_threads_tests ${name})
  endif()
endfunction()

set(INTENTBODY_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support)
set(INTENTBODY_LAYER_SRC ${INTENTBODY_SOURCE_DIR}/layer)

# Every area has its own folder with its own CMakeLists.txt.
foreach(area support estimator motion training evaluation layer tools mock_runtime layout package windows)
  add_subdirectory(${area})
endforeach()
