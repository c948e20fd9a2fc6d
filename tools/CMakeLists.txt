# The `intentbody` command: one file per subcommand (cmd_*.cpp), each registers itself (cli.h).
# sheet_svg.{h,cpp}: the SVG frame sheet drawn by `intentbody view` and by intentbody-demo.
add_library(intentbody_sheet STATIC sheet_svg.cpp)
target_include_directories(intentbody_sheet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(intentbody_sheet PUBLIC IntentBody::estimator)

file(GLOB INTENTBODY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(intentbody main.cpp cli.cpp ${INTENTBODY_CLI_SOURCES})
target_link_libraries(intentbody PRIVATE IntentBody::evaluation IntentBody::training IntentBody::motion intentbody_sheet
  intentbody_layer_config OpenXR::openxr_loader)  # cmd_doctor.cpp: the layer's config reading, the loader
target_compile_definitions(intentbody PRIVATE INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}")
install(TARGETS intentbody RUNTIME DESTINATION bin)
foreach(sub demo_client)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
