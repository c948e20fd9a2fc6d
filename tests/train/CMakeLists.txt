intentbody_add_test(train_tests SOURCES
  train_lstm_test.cpp
  LIBS IntentBody::inference)
