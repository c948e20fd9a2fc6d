# The run-time estimator: what runs inside every OpenXR app (features, resampler, networks, model
# files, the streaming estimator and its body fit, the recording format). Pure C++, no OpenXR
# headers, and no other project library: the only one the layer links.
file(GLOB INTENTBODY_ESTIMATOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(intentbody_estimator STATIC ${INTENTBODY_ESTIMATOR_SOURCES})
add_library(IntentBody::estimator ALIAS intentbody_estimator)
target_include_directories(intentbody_estimator PUBLIC ${INTENTBODY_SOURCE_DIR})
target_link_libraries(intentbody_estimator PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(intentbody_estimator PUBLIC EIGEN_MPL2_ONLY)
