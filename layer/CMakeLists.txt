# The API layer: a module library exporting only xrNegotiateLoaderApiLayerInterface, plus its
# manifests: an explicit one (build/layer/) and an implicit one under build/share/ for the
# loader's XDG search, both with the absolute build path; install gets its own.
include(GNUInstallDirs)
file(GLOB INTENTBODY_LAYER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(XrApiLayer_intentbody MODULE ${INTENTBODY_LAYER_SOURCES})
# Named as OpenXR layers are on each OS: libXrApiLayer_intentbody.so, XrApiLayer_intentbody.dll.
if(WIN32)
  set(INTENTBODY_LAYER_PREFIX "")
else()
  set(INTENTBODY_LAYER_PREFIX "lib")
endif()
set(INTENTBODY_LAYER_FILE_NAME ${INTENTBODY_LAYER_PREFIX}XrApiLayer_intentbody${CMAKE_SHARED_MODULE_SUFFIX})
target_include_directories(XrApiLayer_intentbody PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The estimator is the only project library the layer links (tests/layer checks the link line).
target_link_libraries(XrApiLayer_intentbody PRIVATE IntentBody::estimator IntentBody::xr Threads::Threads ${CMAKE_DL_LIBS})
if(WIN32)
  target_link_libraries(XrApiLayer_intentbody PRIVATE ws2_32)  # platform.cpp: the live view's UDP socket
endif()
if(NOT WIN32)  # Windows: below, with the rest of its one-folder layout
  set(INTENTBODY_LAYER_CONFIG_DEFINITIONS INTENTBODY_DEFAULT_CONFIG="${INTENTBODY_SOURCE_DIR}/manifest/intentbody.json")
  target_compile_definitions(XrApiLayer_intentbody PRIVATE ${INTENTBODY_LAYER_CONFIG_DEFINITIONS})
endif()
set_target_properties(XrApiLayer_intentbody PROPERTIES
  PREFIX "${INTENTBODY_LAYER_PREFIX}"
  OUTPUT_NAME XrApiLayer_intentbody
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
if(NOT WIN32 AND NOT APPLE)
  target_link_options(XrApiLayer_intentbody PRIVATE
    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/layer.map -Wl,-Bsymbolic -Wl,--no-undefined)
  set_property(TARGET XrApiLayer_intentbody APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/layer.map)
endif()

set(INTENTBODY_LAYER_FILE ${CMAKE_CURRENT_BINARY_DIR}/${INTENTBODY_LAYER_FILE_NAME})
set(INTENTBODY_MANIFEST_TEMPLATE ${INTENTBODY_SOURCE_DIR}/manifest/XrApiLayer_intentbody.json.in)
if(WIN32)
  # Windows: one folder holds the DLL, its manifest (library_path relative to the manifest's
  # folder, so the same manifest serves the build folder and the installed one), the default
  # config beside the DLL and models/ (packaging/windows/intentbody.nsi installs that folder under
  # Program Files; the loader finds the manifest through the registry). No source-tree fallbacks:
  # a build folder's paths mean nothing on the machine the DLL runs on.
  # "./": a bare file name would be looked for on the system's library path, not beside the manifest.
  set(INTENTBODY_LAYER_LIBRARY_PATH ./${INTENTBODY_LAYER_FILE_NAME})
  configure_file(${INTENTBODY_MANIFEST_TEMPLATE} ${CMAKE_CURRENT_BINARY_DIR}/XrApiLayer_intentbody.json @ONLY)
  set(INTENTBODY_LAYER_CONFIG_DEFINITIONS INTENTBODY_DEFAULT_CONFIG="")
  set(INTENTBODY_INSTALLED_MODELS models)
  target_compile_definitions(XrApiLayer_intentbody PRIVATE INTENTBODY_DEFAULT_CONFIG=""
    INTENTBODY_INSTALLED_MODELS="${INTENTBODY_INSTALLED_MODELS}" INTENTBODY_SOURCE_MODELS="")
  list(APPEND INTENTBODY_LAYER_CONFIG_DEFINITIONS
    INTENTBODY_INSTALLED_MODELS="${INTENTBODY_INSTALLED_MODELS}" INTENTBODY_SOURCE_MODELS="")
  install(TARGETS XrApiLayer_intentbody LIBRARY DESTINATION .)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/XrApiLayer_intentbody.json DESTINATION .)
  install(DIRECTORY ${INTENTBODY_SOURCE_DIR}/models/ DESTINATION models FILES_MATCHING PATTERN "*.safetensors")
  set(INTENTBODY_CONFIG_DESTINATION .)
else()
  set(INTENTBODY_LAYER_LIBRARY_PATH ${INTENTBODY_LAYER_FILE})
  configure_file(${INTENTBODY_MANIFEST_TEMPLATE} ${CMAKE_CURRENT_BINARY_DIR}/XrApiLayer_intentbody.json @ONLY)
  configure_file(${INTENTBODY_MANIFEST_TEMPLATE}
    ${CMAKE_BINARY_DIR}/share/openxr/1/api_layers/implicit.d/XrApiLayer_intentbody.json @ONLY)
  # Installed: relative to the manifest's folder (<prefix>/share/openxr/1/api_layers/implicit.d), so
  # it is right for any --prefix chosen at install time.
  file(RELATIVE_PATH INTENTBODY_LAYER_LIBRARY_PATH
    /prefix/${CMAKE_INSTALL_DATADIR}/openxr/1/api_layers/implicit.d /prefix/${CMAKE_INSTALL_LIBDIR}/${INTENTBODY_LAYER_FILE_NAME})
  configure_file(${INTENTBODY_MANIFEST_TEMPLATE} ${CMAKE_CURRENT_BINARY_DIR}/install/XrApiLayer_intentbody.json @ONLY)

  install(TARGETS XrApiLayer_intentbody LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/XrApiLayer_intentbody.json
    DESTINATION ${CMAKE_INSTALL_DATADIR}/openxr/1/api_layers/implicit.d)
  # The default config sits next to the library, where the layer looks first; its model path is
  # rewritten to the installed models (the source tree's points at ../models/).
  install(DIRECTORY ${INTENTBODY_SOURCE_DIR}/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/intentbody/models
    FILES_MATCHING PATTERN "*.safetensors")
  file(RELATIVE_PATH INTENTBODY_INSTALLED_MODELS /prefix/${CMAKE_INSTALL_LIBDIR} /prefix/${CMAKE_INSTALL_DATADIR}/intentbody/models)
  # Where a config without "model" finds the mode's shipped model: beside the installed library
  # (relative to its folder), else in the source tree.
  list(APPEND INTENTBODY_LAYER_CONFIG_DEFINITIONS
    INTENTBODY_INSTALLED_MODELS="${INTENTBODY_INSTALLED_MODELS}" INTENTBODY_SOURCE_MODELS="${INTENTBODY_SOURCE_DIR}/models")
  target_compile_definitions(XrApiLayer_intentbody PRIVATE
    INTENTBODY_INSTALLED_MODELS="${INTENTBODY_INSTALLED_MODELS}" INTENTBODY_SOURCE_MODELS="${INTENTBODY_SOURCE_DIR}/models")
  set(INTENTBODY_CONFIG_DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
# The layer's config reading as `intentbody doctor` runs it: the same sources and definitions.
add_library(intentbody_layer_config STATIC config.cpp log.cpp platform.cpp)
target_include_directories(intentbody_layer_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_compile_definitions(intentbody_layer_config PRIVATE ${INTENTBODY_LAYER_CONFIG_DEFINITIONS})
target_link_libraries(intentbody_layer_config PUBLIC IntentBody::estimator IntentBody::xr ${CMAKE_DL_LIBS})
if(WIN32)
  target_link_libraries(intentbody_layer_config PUBLIC ws2_32)  # platform.cpp's socket
endif()
file(READ ${INTENTBODY_SOURCE_DIR}/manifest/intentbody.json INTENTBODY_CONFIG_TEXT)
string(REPLACE "\"../models/" "\"${INTENTBODY_INSTALLED_MODELS}/" INTENTBODY_CONFIG_TEXT "${INTENTBODY_CONFIG_TEXT}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/install/intentbody.json "${INTENTBODY_CONFIG_TEXT}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${INTENTBODY_SOURCE_DIR}/manifest/intentbody.json)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/install/intentbody.json DESTINATION ${INTENTBODY_CONFIG_DESTINATION})
