# Pure C++ library shared by the layer, the tools and the tests. No OpenXR headers here.
file(GLOB INTENTBODY_INFERENCE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(intentbody_inference STATIC ${INTENTBODY_INFERENCE_SOURCES})
add_library(IntentBody::inference ALIAS intentbody_inference)
target_include_directories(intentbody_inference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(intentbody_inference PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(intentbody_inference PUBLIC EIGEN_MPL2_ONLY)
