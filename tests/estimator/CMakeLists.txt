intentbody_add_test(estimator_tests SOURCES
  rotation_fk_test.cpp pose_codec_test.cpp features_test.cpp resampler_test.cpp network_test.cpp
  model_file_test.cpp estimator_test.cpp parity_test.cpp body_fit_test.cpp recording_file_test.cpp
  still_feet_test.cpp adaptation_file_test.cpp mode_switch_test.cpp
  LIBS IntentBody::estimator IntentBody::training)
# Its own executable: heap_counter.cpp replaces the C allocator of the whole process.
intentbody_add_test(estimator_no_alloc_tests SOURCES no_alloc_test.cpp ${INTENTBODY_TEST_SUPPORT}/heap_counter.cpp
  LIBS IntentBody::estimator IntentBody::training ${CMAKE_DL_LIBS})
