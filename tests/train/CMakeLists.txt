intentbody_add_test(train_tests SOURCES
  train_lstm_test.cpp
  fk_grad_test.cpp
  train_extra_loss_test.cpp
  LIBS IntentBody::inference)
