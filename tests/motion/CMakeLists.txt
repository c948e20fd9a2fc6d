intentbody_add_test(motion_tests SOURCES
  bvh_test.cpp asf_amc_test.cpp motion_test.cpp retarget_test.cpp motion_library_test.cpp operator_sim_test.cpp dataset_test.cpp still_stance_test.cpp
  LIBS IntentBody::motion)
