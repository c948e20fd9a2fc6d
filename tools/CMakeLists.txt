# The `intentbody` command: one file per subcommand (cmd_*.cpp), each registers itself (cli.h).
# sheet_svg.{h,cpp}: the SVG frame sheet drawn by `intentbody view` and by intentbody-demo.
add_library(intentbody_sheet STATIC sheet_svg.cpp)
target_include_directories(intentbody_sheet PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(intentbody_sheet PUBLIC IntentBody::estimator)

# view_page.{h,cpp}: the 3D page of `intentbody view` and `eval --save`'s replays. Its files
# (viewer.html, viewer.js, and three.js, which scripts/bootstrap installs from npm into
# tools/viewer/node_modules) are copied to build/share/intentbody/viewer and installed beside the
# models; a page inlines them all.
include(GNUInstallDirs)
set(INTENTBODY_VIEWER_OUT ${CMAKE_BINARY_DIR}/share/intentbody/viewer)
set(INTENTBODY_THREE ${CMAKE_CURRENT_SOURCE_DIR}/viewer/node_modules/three/build/three.module.min.js)
configure_file(viewer/viewer.html ${INTENTBODY_VIEWER_OUT}/viewer.html COPYONLY)
configure_file(viewer/viewer.js ${INTENTBODY_VIEWER_OUT}/viewer.js COPYONLY)
if(EXISTS ${INTENTBODY_THREE})
  configure_file(${INTENTBODY_THREE} ${INTENTBODY_VIEWER_OUT}/three.module.min.js COPYONLY)
else()
  message(STATUS "three.js not installed (scripts/bootstrap runs npm ci in tools/viewer): `intentbody view` writes no 3D page")
endif()
install(DIRECTORY ${INTENTBODY_VIEWER_OUT}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/intentbody/viewer)
add_library(intentbody_view_page STATIC view_page.cpp live_server.cpp)
target_include_directories(intentbody_view_page PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(intentbody_view_page PUBLIC IntentBody::motion)
target_include_directories(intentbody_view_page PUBLIC ${INTENTBODY_SOURCE_DIR})  # layer/live_view.h (live_server.h)
target_compile_definitions(intentbody_view_page PRIVATE
  INTENTBODY_VIEWER_BUILD_DIR="${INTENTBODY_VIEWER_OUT}"
  INTENTBODY_VIEWER_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/intentbody/viewer")

# guide.{h,cpp}: the plan and capture of `calibrate --guide` (a library for its tests).
add_library(intentbody_guide STATIC guide.cpp)
target_include_directories(intentbody_guide PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${INTENTBODY_SOURCE_DIR})  # layer/live_view.h
target_link_libraries(intentbody_guide PUBLIC IntentBody::motion)

file(GLOB INTENTBODY_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(intentbody main.cpp cli.cpp adapt_run.cpp ${INTENTBODY_CLI_SOURCES})
target_link_libraries(intentbody PRIVATE IntentBody::evaluation IntentBody::training IntentBody::motion intentbody_sheet
  intentbody_view_page intentbody_guide intentbody_layer_config OpenXR::openxr_loader)  # cmd_doctor.cpp: the layer's config reading, the loader
target_compile_definitions(intentbody PRIVATE INTENTBODY_SOURCE_DIR="${INTENTBODY_SOURCE_DIR}")
install(TARGETS intentbody RUNTIME DESTINATION bin)
foreach(sub demo_client)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
