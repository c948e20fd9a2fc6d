cmake_minimum_required(VERSION 3.20)
project(IntentBody VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(INTENTBODY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(INTENTBODY_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
# What the binaries may assume of the CPU (-march=): a portable baseline, since the layer loads
# into every OpenXR app of the machine it is installed on. The LSTM kernels for AVX2 and AVX-512
# are built whatever this says and picked at run time (estimator/cpu_kernels.h). "native" is for
# local experiments only; "" leaves the compiler's default.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(INTENTBODY_ARCH_DEFAULT "x86-64-v2")
else()
  set(INTENTBODY_ARCH_DEFAULT "")
endif()
set(INTENTBODY_ARCH "${INTENTBODY_ARCH_DEFAULT}" CACHE STRING "-march= of every binary (x86-64-v2, native, or empty)")
# Sanitizers (scripts/sanitize): "address" = AddressSanitizer (with LeakSanitizer) and UBSan,
# "thread" = ThreadSanitizer; "" or OFF = none. ON still means "address" (the option's old form).
# The two cannot share a build: both replace the allocator and the thread start-up.
set(INTENTBODY_SANITIZE "" CACHE STRING "Sanitizer build: \"\" (none), address (ASan + UBSan) or thread (TSan)")
set_property(CACHE INTENTBODY_SANITIZE PROPERTY STRINGS "" address thread)
# Only the estimator library and the layer: no tools, tests or benchmarks (scripts/check-windows).
option(INTENTBODY_LIBRARIES_ONLY "Build only the estimator library and the layer" OFF)
# Windows cross builds (scripts/check-wine): with the libraries, the mock runtime as a DLL and the
# programs that run under Wine (tests/windows: the test client in the loader's role, the platform check).
option(INTENTBODY_WINE_CHECK "Windows cross builds: also the mock runtime DLL and tests/windows" OFF)
option(INTENTBODY_WERROR "Treat compiler warnings in the project's code as errors (CI)" OFF)
# libFuzzer targets (tests/fuzz/, scripts/fuzz): clang only, every project library built with
# ASan + UBSan and the fuzzer's coverage; only the libraries the targets need, no tools, tests or
# benchmarks.
option(INTENTBODY_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
# Cross builds: Eigen, nlohmann/json and the OpenXR headers (all header-only) from this one folder
# instead of find_package, so the host's /usr/include never reaches the cross compiler.
set(INTENTBODY_DEPS_INCLUDE_DIR "" CACHE PATH "Folder holding Eigen/, nlohmann/ and openxr/ (cross builds)")

if(MSVC)
  add_compile_options(/W4)
else()
  # -Wno-missing-field-initializers: the OpenXR idiom `XrFoo x{XR_TYPE_FOO};` value-initialises
  # the remaining members on purpose (aggregate initialisation zero-fills them).
  add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-missing-field-initializers)
  if(INTENTBODY_WERROR)
    # GCC's middle-end warnings (array bounds, maybe-uninitialised, restrict) depend on the
    # optimiser and the target CPU and misfire inside Eigen's vector kernels: printed, not fatal.
    add_compile_options(-Werror -Wno-error=array-bounds -Wno-error=maybe-uninitialized -Wno-error=restrict
                        -Wno-error=stringop-overflow)
  endif()
  if(INTENTBODY_ARCH)
    add_compile_options(-march=${INTENTBODY_ARCH})
  endif()
endif()
if(INTENTBODY_SANITIZE STREQUAL "ON" OR INTENTBODY_SANITIZE STREQUAL "address")
  # -fno-sanitize-recover: a UBSan report aborts the process (UBSan's default is to print and
  # carry on), so it fails the test that triggered it instead of scrolling past in its log.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  set(INTENTBODY_SANITIZER address)
elseif(INTENTBODY_SANITIZE STREQUAL "thread")
  # -Wno-tsan: GCC warns that TSan does not model std::atomic_thread_fence. The only fences are
  # in layer/seqlock.h, where every word they order is itself an atomic, so TSan sees no race
  # there with or without the fence; the warning would otherwise fail an INTENTBODY_WERROR build.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
  set(INTENTBODY_SANITIZER thread)
elseif(INTENTBODY_SANITIZE)
  message(FATAL_ERROR "INTENTBODY_SANITIZE must be empty, address or thread (is '${INTENTBODY_SANITIZE}')")
else()
  set(INTENTBODY_SANITIZER "")
endif()

if(INTENTBODY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "INTENTBODY_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(INTENTBODY_SANITIZER)
    message(FATAL_ERROR "INTENTBODY_FUZZ brings its own sanitizers: leave INTENTBODY_SANITIZE empty")
  endif()
  # The libraries get the coverage instrumentation without libFuzzer's main (fuzzer-no-link); the
  # targets link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt). A UBSan report aborts, as in the
  # address build, so libFuzzer stops on it and keeps the input.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
  set(INTENTBODY_SANITIZER address)
endif()

if(INTENTBODY_DEPS_INCLUDE_DIR)
  foreach(dep Eigen3::Eigen nlohmann_json::nlohmann_json OpenXR::headers)
    add_library(${dep} INTERFACE IMPORTED)
    set_target_properties(${dep} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES ${INTENTBODY_DEPS_INCLUDE_DIR})
  endforeach()
else()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(nlohmann_json 3.10 REQUIRED)
  find_package(OpenXR REQUIRED)
endif()
find_package(Threads REQUIRED)

# The shipped models and the default config, known to every part at build time.
set(INTENTBODY_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

# estimator/ is all the layer links; motion/, training/ and evaluation/ serve the tools and tests.
add_subdirectory(estimator)
add_subdirectory(xr)
add_subdirectory(layer)
if(INTENTBODY_LIBRARIES_ONLY)
  if(WIN32 AND INTENTBODY_WINE_CHECK)
    add_subdirectory(tests/mock_runtime)
    add_subdirectory(tests/windows)
  endif()
  return()
endif()
add_subdirectory(motion)
add_subdirectory(training)
if(INTENTBODY_FUZZ)
  # The fuzz build is the targets and what they link: nothing below (scripts/fuzz builds only them).
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(evaluation)
add_subdirectory(tools)

# A Debian package (`cpack -G DEB` in the build folder): the layer in /usr/lib, its implicit
# manifest in the system's /usr/share/openxr/1/api_layers/implicit.d, the default config beside
# the layer, the models in /usr/share/intentbody/models and the `intentbody` command. No
# maintainer scripts: removing the package removes every file it installed (tests/package).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME intentbody)
set(CPACK_PACKAGE_VENDOR "IntentBody")
set(CPACK_PACKAGE_CONTACT "IntentBody engineers <intentbody@example.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "OpenXR API layer: a full-body avatar from a headset and two controllers")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION libs)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # dpkg-shlibdeps: libc6, libstdc++6, libopenxr-loader1 (intentbody doctor)
include(CPack)

if(INTENTBODY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(INTENTBODY_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()
