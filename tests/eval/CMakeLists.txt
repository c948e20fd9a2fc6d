intentbody_add_test(eval_tests SOURCES
  train_data_test.cpp
  train_eval_test.cpp
  shipped_model_test.cpp
  LIBS IntentBody::inference)
