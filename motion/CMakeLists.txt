# Motion data for the tools: BVH import and retargeting, pose solving, motion clips and the
# motion library, the operator model, datasets, height calibration from a recording.
file(GLOB INTENTBODY_MOTION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(intentbody_motion STATIC ${INTENTBODY_MOTION_SOURCES})
add_library(IntentBody::motion ALIAS intentbody_motion)
target_link_libraries(intentbody_motion PUBLIC IntentBody::estimator)
