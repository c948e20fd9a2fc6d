intentbody_add_test(evaluation_tests SOURCES
  metrics_test.cpp train_eval_test.cpp shipped_model_test.cpp
  LIBS IntentBody::evaluation IntentBody::training)
