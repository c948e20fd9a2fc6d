# Body-tracking endpoints: unit tests of the joint maps and the worker, integration tests through
# the real loader with the mock runtime, and the app-visible cost benchmark.
intentbody_add_test(body_tracking_joint_map_test
  SOURCES joint_map_test.cpp ${INTENTBODY_SOURCE_DIR}/layer/joint_map.cpp
  LIBS IntentBody::inference OpenXR::headers)
target_include_directories(body_tracking_joint_map_test PRIVATE ${INTENTBODY_SOURCE_DIR})

intentbody_add_test(body_tracking_worker_test
  SOURCES estimator_worker_test.cpp ${INTENTBODY_SOURCE_DIR}/layer/estimator_worker.cpp
          ${INTENTBODY_SOURCE_DIR}/layer/joint_map.cpp ${INTENTBODY_SOURCE_DIR}/layer/log.cpp
          ${INTENTBODY_SOURCE_DIR}/layer/platform.cpp
  LIBS IntentBody::inference OpenXR::headers ${CMAKE_DL_LIBS})
target_include_directories(body_tracking_worker_test PRIVATE ${INTENTBODY_SOURCE_DIR})
