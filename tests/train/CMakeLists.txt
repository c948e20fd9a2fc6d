intentbody_add_test(train_tests SOURCES
  train_lstm_test.cpp
  fk_grad_test.cpp
  train_extra_loss_test.cpp
  LIBS IntentBody::inference)

# Its own executable: heap_counter.cpp replaces the C allocator of the whole process.
intentbody_add_test(train_alloc_tests SOURCES
  train_alloc_test.cpp
  ${INTENTBODY_SOURCE_DIR}/tests/body_tracking/heap_counter.cpp
  LIBS IntentBody::inference ${CMAKE_DL_LIBS})
