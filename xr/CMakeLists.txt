# OpenXR-side declarations shared by the layer, the mock runtime, the demo client and the tests:
# the body-tracking extension types, the loader negotiation structs, the core function list.
# Headers only.
add_library(intentbody_xr INTERFACE)
add_library(IntentBody::xr ALIAS intentbody_xr)
target_include_directories(intentbody_xr INTERFACE ${INTENTBODY_SOURCE_DIR})
target_link_libraries(intentbody_xr INTERFACE OpenXR::headers)
