intentbody_add_test(training_tests SOURCES
  train_lstm_test.cpp fk_grad_test.cpp train_extra_loss_test.cpp train_data_test.cpp adapt_test.cpp
  LIBS IntentBody::training IntentBody::evaluation
  LABELS threads)  # the trainer splits each batch over threads

# Its own executable: heap_counter.cpp replaces the C allocator of the whole process.
intentbody_add_test(training_alloc_tests SOURCES
  train_alloc_test.cpp ${INTENTBODY_TEST_SUPPORT}/heap_counter.cpp
  LIBS IntentBody::training ${CMAKE_DL_LIBS})
