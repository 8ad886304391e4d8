cmake_minimum_required(VERSION 3.25)
# One version: the header's TC_VERSION_* (tc_version(), the library's file name, the package)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/capi/include/tearcloth.h _tc_version_lines
  REGEX "^#define TC_VERSION_(MAJOR|MINOR|PATCH) [0-9]+")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*TC_VERSION_${_part} ([0-9]+).*" "\\1" _tc_${_part} "${_tc_version_lines}")
endforeach()
project(tearcloth VERSION ${_tc_MAJOR}.${_tc_MINOR}.${_tc_PATCH} LANGUAGES C CXX)

# ---------------------------------------------------------------- options
set(TC_WITH_CUDA AUTO CACHE STRING "Build the CUDA backend: AUTO (when nvcc is found), ON or OFF")
set_property(CACHE TC_WITH_CUDA PROPERTY STRINGS AUTO ON OFF)
# Players' GPUs (Turing, Ampere, Ada) and Hopper as machine code, plus PTX of
# the newest so that later cards run it through the driver's compiler.
set(TC_CUDA_ARCHITECTURES "75-real;86-real;89-real;90" CACHE STRING "CUDA architectures of the CUDA backend")
option(TC_BUILD_TESTS "Build the test suites" ON)
option(TC_BUILD_PYTHON "Build the Python module" ON)
option(TC_BUILD_CSHARP "Build the C# binding and its tests, and check the Unity package, where Mono is found" ON)
option(TC_BUILD_SAMPLES "Build the sample host and the benchmark" ON)
set(TC_SANITIZE "" CACHE STRING "Sanitizers for every C and C++ target, e.g. address,undefined (CPU-only builds: see scripts/run_sanitized_tests.sh)")
option(TC_FUZZ "Build the libFuzzer target over the C API (Clang; see scripts/run_fuzz.sh)" OFF)
set(TC_DEPS_DIR "" CACHE PATH "Optional folder with header-only dependencies (eigen3/, catch2/, stb/, tiny_obj_loader.h) and googletest/ sources")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_CUDA_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

if(TC_SANITIZE)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "TC_SANITIZE needs GCC or Clang")
  endif()
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:-fsanitize=${TC_SANITIZE};-fno-omit-frame-pointer;-fno-sanitize-recover=all>")
  add_link_options("-fsanitize=${TC_SANITIZE}")
endif()
if(TC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TC_FUZZ needs Clang (libFuzzer)")
  endif()
  add_compile_options("$<$<COMPILE_LANGUAGE:C,CXX>:-fsanitize=fuzzer-no-link>")
endif()

set(TC_HAVE_CUDA OFF)
if(NOT TC_WITH_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    set(CMAKE_CUDA_ARCHITECTURES ${TC_CUDA_ARCHITECTURES})
    enable_language(CUDA)
    set(CMAKE_CUDA_STANDARD 17)
    set(CMAKE_CUDA_STANDARD_REQUIRED ON)
    set(TC_HAVE_CUDA ON)
  elseif(TC_WITH_CUDA STREQUAL "ON")
    message(FATAL_ERROR "TC_WITH_CUDA=ON but no CUDA compiler was found")
  endif()
endif()
message(STATUS "tearcloth: CUDA backend ${TC_HAVE_CUDA} (${TC_CUDA_ARCHITECTURES})")

find_package(Threads REQUIRED)

# ---------------------------------------------------------------- library
# One set of objects builds both the shared plugin (which exports only the C
# API) and a static archive that the native tests link to reach internals.
set(TC_NATIVE_SOURCES
  native/core/host_mesh.cpp
  native/core/memory.cpp
  native/topology/validate_mesh.cpp
  native/topology/locality_order.cpp
  native/exec/thread_pool.cpp
  native/remesh/knife.cpp
  native/backends/backend_cpu.cpp
  native/backends/pd_frame_team.cpp
  capi/src/api_library.cpp
  capi/src/api_context.cpp
  capi/src/api_desc.cpp
  capi/src/api_cloth.cpp
  capi/src/api_cut.cpp
  capi/src/api_heat.cpp
  capi/src/api_render.cpp
  capi/src/api_mesh.cpp)
if(TC_HAVE_CUDA)
  list(APPEND TC_NATIVE_SOURCES native/backends/backend_cuda.cu native/backends/render_targets_cuda.cu)
else()
  list(APPEND TC_NATIVE_SOURCES native/backends/backend_none.cpp)
endif()

add_library(tearcloth_objects OBJECT ${TC_NATIVE_SOURCES})
target_include_directories(tearcloth_objects PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}/capi/include
  ${CMAKE_CURRENT_SOURCE_DIR}/native)
target_compile_definitions(tearcloth_objects PRIVATE TC_BUILDING_LIBRARY)
target_link_libraries(tearcloth_objects PUBLIC Threads::Threads)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # -ffp-contract=off: no fused multiply-adds, so that the CPU backend does the
  # same IEEE operations as the GPU (built with --fmad=false) and both give
  # bit-identical meshes and near-identical trajectories. -fno-math-errno and
  # -fno-trapping-math change no result (nothing reads errno or the floating-
  # point flags): sqrtf becomes one instruction, and a select between two
  # computed values need not be a branch, so that the solver's batches of
  # elements vectorise (backends/pd_frame_team.h).
  target_compile_options(tearcloth_objects PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -ffp-contract=off -fno-math-errno -fno-trapping-math>)
endif()
if(TC_HAVE_CUDA)
  find_package(CUDAToolkit REQUIRED)
  target_compile_options(tearcloth_objects PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--extended-lambda --fmad=false>
    # the host compiler's half of the same rules, in its own dialect (MSVC:
    # /fp:precise, the default, contracts nothing and hides what is not exported)
    $<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<NOT:$<CXX_COMPILER_ID:MSVC>>>:-Xcompiler=-fvisibility=hidden,-ffp-contract=off>)
  target_link_libraries(tearcloth_objects PUBLIC CUDA::cudart_static)
  target_compile_definitions(tearcloth_objects PUBLIC TC_HAVE_CUDA=1)
endif()

add_library(tearcloth SHARED $<TARGET_OBJECTS:tearcloth_objects>)
add_library(tearcloth::tearcloth ALIAS tearcloth)  # the name a host sees through find_package
target_include_directories(tearcloth PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/capi/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(tearcloth PRIVATE Threads::Threads)
if(TC_HAVE_CUDA)
  target_link_libraries(tearcloth PRIVATE CUDA::cudart_static)
  set_target_properties(tearcloth PROPERTIES CUDA_RUNTIME_LIBRARY Static)
endif()
set_target_properties(tearcloth PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  LINKER_LANGUAGE CXX)
if(WIN32)
  # tearcloth.dll, the name DllImport("tearcloth") and LoadLibrary look for
  # (MinGW would call it libtearcloth.dll)
  set_target_properties(tearcloth PROPERTIES PREFIX "" IMPORT_PREFIX "")
endif()
if(UNIX AND NOT APPLE)
  # Only tc_* leaves the library, also from the template code that the CUDA
  # host compiler instantiates with default visibility.
  target_link_options(tearcloth PRIVATE -Wl,--no-undefined
    -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/src/exports.map)
  set_property(TARGET tearcloth APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/src/exports.map)
endif()

add_library(tearcloth_static STATIC $<TARGET_OBJECTS:tearcloth_objects>)
target_link_libraries(tearcloth_static PUBLIC tearcloth_objects)
target_compile_definitions(tearcloth_static INTERFACE TC_STATIC)
set_target_properties(tearcloth_static PROPERTIES LINKER_LANGUAGE CXX)

# cmake --install gives find_package(tearcloth CONFIG) and tearcloth::tearcloth
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS tearcloth EXPORT tearclothTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES capi/include/tearcloth.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_tc_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/tearcloth)
install(EXPORT tearclothTargets NAMESPACE tearcloth:: DESTINATION ${_tc_cmake_dir})
configure_package_config_file(cmake/tearclothConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/tearclothConfig.cmake
  INSTALL_DESTINATION ${_tc_cmake_dir})
# 1.x hosts work with any later 1.y library (struct_size keeps old structs valid)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tearclothConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tearclothConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/tearclothConfigVersion.cmake
  DESTINATION ${_tc_cmake_dir})

# ---------------------------------------------------------------- header-only deps
find_path(TC_STB_DIR stb_image_write.h PATHS ${TC_DEPS_DIR}/stb /usr/include/stb NO_DEFAULT_PATH)
find_path(TC_TINYOBJ_DIR tiny_obj_loader.h PATHS ${TC_DEPS_DIR} /usr/include NO_DEFAULT_PATH)

if(TC_BUILD_SAMPLES)
  add_subdirectory(sample_host)
  add_subdirectory(bench)
endif()
if(TC_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()
if(TC_BUILD_CSHARP)
  add_subdirectory(bindings/csharp)  # skipped where Mono is missing
endif()
if(TC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
