// Windows only: what the test client (xr_client.cpp) links instead of the Khronos loader. It defines
// the OpenXR functions the client calls (xrCreateInstance, xrGetInstanceProcAddr, ...) and answers
// them one of two ways:
//  - the loader's role, played as the Khronos loader plays it on Windows: the active runtime's
//    manifest from HKLM\SOFTWARE\Khronos\OpenXR\1\ActiveRuntime, the implicit layers' manifests
//    from the value names under HKLM (then HKCU) ...\ApiLayers\Implicit whose DWORD is 0, each
//    manifest's disable_environment / enable_environment honoured, library_path resolved against
//    the manifest's folder when it holds a separator, LoadLibraryW, xrNegotiateLoader*Interface,
//    then the chain of layers down to the runtime built for xrCreateInstance;
//  - or the real loader: a Khronos openxr_loader.dll, loaded with LoadLibraryW, every call
//    forwarded to its exports (the local check of docs/architecture.md, "Windows").
#pragma once
#include <string>
#include <vector>

namespace loader_role {

struct Setup {
    std::string khronos_loader;  // "": play the loader's role; else the openxr_loader.dll to use
};

// Prepares the dispatch. False with `error` set when the Khronos loader cannot be loaded; the
// loader role reads the registry and manifests only at the first OpenXR call.
bool init(const Setup& setup, std::string* error);

// What the loader role found and did (the layers in the chain, the runtime, anything skipped and
// why), for the client to print. Empty with the Khronos loader.
const std::vector<std::string>& report();

}  // namespace loader_role
