# The evaluator: a model streamed over held-out clips as the layer runs it, and the metrics.
file(GLOB INTENTBODY_EVALUATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(intentbody_evaluation STATIC ${INTENTBODY_EVALUATION_SOURCES})
add_library(IntentBody::evaluation ALIAS intentbody_evaluation)
target_link_libraries(intentbody_evaluation PUBLIC IntentBody::motion)
