# The C# binding (TearCloth.dll) and its test (csharp_tests.exe), compiled
# with Mono's mcs and run with mono. Included from the top level after the
# `tearcloth` target exists; without mcs or mono it is skipped.
#
# Build tree: both assemblies go to this directory's binary dir. Mono resolves
# DllImport("tearcloth") to libtearcloth.so through the loader's search path,
# so the test runs with the library's directory prepended to it. The backend
# comes from TC_TEST_BACKEND ("cpu" default, "cuda" or "auto") in the
# environment ctest runs in, as for the other suites.

find_program(TC_MCS_EXECUTABLE mcs)
find_program(TC_MONO_EXECUTABLE mono)
if(NOT TC_MCS_EXECUTABLE OR NOT TC_MONO_EXECUTABLE)
  message(STATUS "tearcloth: mcs or mono not found: the C# binding is not built")
  return()
endif()
if(NOT TARGET tearcloth)
  message(WARNING "tearcloth: bindings/csharp needs the `tearcloth` target: the C# binding is not built")
  return()
endif()
message(STATUS "tearcloth: C# binding with ${TC_MCS_EXECUTABLE}")

# -langversion:latest: C# 7.3's `fixed` over Span<T>, which the binding uses
# to pin caller buffers without copying. Span<T> is in Mono's corlib and
# Vector3/Matrix4x4 in System.Numerics.dll.
set(TC_MCS_FLAGS -nologo -langversion:latest -unsafe -optimize+ -debug -warn:4 -r:System.Numerics.dll)

set(_tc_cs_sources
  ${CMAKE_CURRENT_SOURCE_DIR}/TearCloth.Native.cs
  ${CMAKE_CURRENT_SOURCE_DIR}/TearCloth.cs)
set(_tc_cs_dll ${CMAKE_CURRENT_BINARY_DIR}/TearCloth.dll)

add_custom_command(
  OUTPUT ${_tc_cs_dll}
  BYPRODUCTS ${_tc_cs_dll}.mdb
  COMMAND ${TC_MCS_EXECUTABLE} ${TC_MCS_FLAGS} -target:library -out:${_tc_cs_dll} ${_tc_cs_sources}
  DEPENDS ${_tc_cs_sources}
  COMMENT "Compiling the C# binding TearCloth.dll"
  VERBATIM)
set(_tc_cs_outputs ${_tc_cs_dll})

get_filename_component(_tc_cs_test_source ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/csharp/TestTearCloth.cs ABSOLUTE)
set(_tc_cs_tests OFF)
if((NOT DEFINED TC_BUILD_TESTS OR TC_BUILD_TESTS) AND EXISTS ${_tc_cs_test_source})
  set(_tc_cs_tests ON)
  set(_tc_cs_exe ${CMAKE_CURRENT_BINARY_DIR}/csharp_tests.exe)
  add_custom_command(
    OUTPUT ${_tc_cs_exe}
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/csharp_tests.exe.mdb
    COMMAND ${TC_MCS_EXECUTABLE} ${TC_MCS_FLAGS} -target:exe -r:${_tc_cs_dll} -out:${_tc_cs_exe} ${_tc_cs_test_source}
    DEPENDS ${_tc_cs_test_source} ${_tc_cs_dll}
    COMMENT "Compiling the C# tests csharp_tests.exe"
    VERBATIM)
  list(APPEND _tc_cs_outputs ${_tc_cs_exe})
  # the getting-started program (docs/getting-started-csharp.md), run as a test
  get_filename_component(_tc_cs_hello_source ${CMAKE_CURRENT_SOURCE_DIR}/../../sample_host/Hello.cs ABSOLUTE)
  set(_tc_cs_hello_exe ${CMAKE_CURRENT_BINARY_DIR}/hello_csharp.exe)
  add_custom_command(
    OUTPUT ${_tc_cs_hello_exe}
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/hello_csharp.exe.mdb
    COMMAND ${TC_MCS_EXECUTABLE} ${TC_MCS_FLAGS} -target:exe -r:${_tc_cs_dll} -out:${_tc_cs_hello_exe} ${_tc_cs_hello_source}
    DEPENDS ${_tc_cs_hello_source} ${_tc_cs_dll}
    COMMENT "Compiling the C# getting-started program hello_csharp.exe"
    VERBATIM)
  list(APPEND _tc_cs_outputs ${_tc_cs_hello_exe})
endif()

add_custom_target(tearcloth_csharp ALL DEPENDS ${_tc_cs_outputs})
# The assemblies need no relinking when the native library changes, but
# building this target must leave a library they can load.
add_dependencies(tearcloth_csharp tearcloth)

if(_tc_cs_tests)
  # Tests are registered only where testing is on, and this directory may be
  # added before the top level turns it on: turning it on here as well keeps
  # csharp_tests registered whichever comes first.
  enable_testing()
  if(WIN32)
    set(_tc_cs_path_var PATH)
  elseif(APPLE)
    set(_tc_cs_path_var DYLD_LIBRARY_PATH)
  else()
    set(_tc_cs_path_var LD_LIBRARY_PATH)
  endif()
  add_test(NAME csharp_tests
    COMMAND ${TC_MONO_EXECUTABLE} --debug ${_tc_cs_exe}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(csharp_tests PROPERTIES
    ENVIRONMENT_MODIFICATION "${_tc_cs_path_var}=path_list_prepend:$<TARGET_FILE_DIR:tearcloth>"
    LABELS "csharp"
    TIMEOUT 300)
  add_test(NAME hello_csharp
    COMMAND ${TC_MONO_EXECUTABLE} --debug ${_tc_cs_hello_exe}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(hello_csharp PROPERTIES
    ENVIRONMENT_MODIFICATION "${_tc_cs_path_var}=path_list_prepend:$<TARGET_FILE_DIR:tearcloth>"
    LABELS "csharp"
    TIMEOUT 120)
endif()
