intentbody_add_test(inference_tests SOURCES
  test_rotation_fk.cpp test_pose_codec.cpp test_features.cpp test_resampler.cpp
  test_network.cpp test_model_file.cpp test_estimator.cpp test_metrics.cpp test_parity.cpp test_body_fit.cpp
  LIBS IntentBody::inference)
# Separate binary: it replaces the global operator new to count allocations.
intentbody_add_test(inference_no_alloc_tests SOURCES test_no_alloc.cpp LIBS IntentBody::inference)
