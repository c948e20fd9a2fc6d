# Cross-compiles for 64-bit Windows with Debian's MinGW-w64 (apt-get install g++-mingw-w64-x86-64).
# Used by scripts/check-windows; a Windows build proper would use MSVC or MSYS2 natively.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(INTENTBODY_MINGW_TRIPLE x86_64-w64-mingw32)
# The posix thread model: GCC 12's default (win32) model has no std::thread / std::mutex.
set(CMAKE_CXX_COMPILER ${INTENTBODY_MINGW_TRIPLE}-g++-posix)
set(CMAKE_RC_COMPILER ${INTENTBODY_MINGW_TRIPLE}-windres)
# Libraries and headers only from the MinGW sysroot (never the host's /usr/include or /usr/lib);
# the header-only dependencies come through INTENTBODY_DEPS_INCLUDE_DIR (CMakeLists.txt).
set(CMAKE_FIND_ROOT_PATH /usr/${INTENTBODY_MINGW_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# No MinGW runtime DLLs next to the layer: libgcc, libstdc++ and winpthread linked in (-static
# covers -static-libgcc -static-libstdc++ and the winpthread the posix thread model needs).
set(CMAKE_MODULE_LINKER_FLAGS_INIT "-static")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-static")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
