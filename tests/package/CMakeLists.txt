# The Debian package (CMakeLists.txt, CPack): built from this build tree, unpacked into a scratch
# root, and run from there only (hello_xr against the mock runtime through the installed layer).
intentbody_add_test(package_tests SOURCES package_test.cpp LIBS intentbody_test_app_harness intentbody_test_process)
target_compile_definitions(package_tests PRIVATE INTENTBODY_CPACK="${CMAKE_CPACK_COMMAND}")
