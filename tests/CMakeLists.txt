include(GoogleTest)

# One helper adds a GoogleTest target: intentbody_add_test(NAME SOURCES... [LIBS ...])
function(intentbody_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}"
    INTENTBODY_BINARY_DIR="${CMAKE_BINARY_DIR}"
    INTENTBODY_SHARED_DIR="${INTENTBODY_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# Every area has its own folder with its own CMakeLists.txt.
file(GLOB INTENTBODY_TEST_AREAS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(area ${INTENTBODY_TEST_AREAS})
  if(IS_DIRECTORY ${area} AND EXISTS ${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
