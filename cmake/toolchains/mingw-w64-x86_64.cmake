# Cross-compiles the CPU backend for 64-bit Windows with Debian's mingw-w64
# (g++-mingw-w64-x86-64-posix: the posix thread model, which std::thread
# needs). scripts/check_windows.sh builds tearcloth.dll and the C API suite
# with it and runs the suite under wine64.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(CMAKE_C_COMPILER x86_64-w64-mingw32-gcc-posix)
set(CMAKE_CXX_COMPILER x86_64-w64-mingw32-g++-posix)
set(CMAKE_RC_COMPILER x86_64-w64-mingw32-windres)
set(CMAKE_FIND_ROOT_PATH /usr/x86_64-w64-mingw32)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# never the build machine's /usr/include (glibc's headers): header-only
# dependencies are handed in by path (TC_CATCH2_DIR, see the script)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# the GCC runtime (libgcc, libstdc++, winpthread) goes inside each binary, so
# that tearcloth.dll needs only the Windows system DLLs
set(CMAKE_SHARED_LINKER_FLAGS_INIT "-static")
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
