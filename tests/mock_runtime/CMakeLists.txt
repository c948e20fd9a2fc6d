# The mock runtime: a real runtime library the Khronos loader loads through XR_RUNTIME_JSON
# (build/tests/mock_runtime/mock_runtime.json). It knows nothing about the layer.
file(GLOB MOCK_RUNTIME_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(intentbody_mock_runtime MODULE ${MOCK_RUNTIME_SOURCES})
target_include_directories(intentbody_mock_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${INTENTBODY_SOURCE_DIR})
target_link_libraries(intentbody_mock_runtime PRIVATE IntentBody::estimator IntentBody::xr Threads::Threads)
set_target_properties(intentbody_mock_runtime PROPERTIES
  PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
if(NOT WIN32)  # a DLL exports what MOCK_EXPORT marks (mock_api.h)
  target_link_options(intentbody_mock_runtime PRIVATE
    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/mock_runtime.map -Wl,-Bsymbolic -Wl,--no-undefined)
endif()
find_package(Vulkan QUIET)
if(Vulkan_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/mock_graphics_vulkan.cpp)
  target_sources(intentbody_mock_runtime PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/mock_graphics_vulkan.cpp)
  target_link_libraries(intentbody_mock_runtime PRIVATE Vulkan::Vulkan)
  target_compile_definitions(intentbody_mock_runtime PRIVATE MOCK_HAS_VULKAN XR_USE_GRAPHICS_API_VULKAN)
endif()
if(WIN32)  # beside its manifest: a relative library_path resolves against the manifest's folder
  set(MOCK_RUNTIME_LIBRARY ./libintentbody_mock_runtime.dll)  # "./": not a search of the library path
else()
  set(MOCK_RUNTIME_LIBRARY ${CMAKE_CURRENT_BINARY_DIR}/libintentbody_mock_runtime.so)
endif()
configure_file(mock_runtime.json.in ${CMAKE_CURRENT_BINARY_DIR}/mock_runtime.json @ONLY)
