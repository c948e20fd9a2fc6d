# The trainer: LSTM forward/backward, FK gradients, training data built from datasets.
file(GLOB INTENTBODY_TRAINING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(intentbody_training STATIC ${INTENTBODY_TRAINING_SOURCES})
add_library(IntentBody::training ALIAS intentbody_training)
target_link_libraries(intentbody_training PUBLIC IntentBody::motion)
