# The `tearcloth` Python module (pybind11), written over the public C API only:
# it includes tearcloth.h and links the shared library target `tearcloth`.
#
# Build tree: the module and a copy of the shared library are put together in
# ${CMAKE_BINARY_DIR}/python (TC_PYTHON_MODULE_DIR); the module's rpath is
# $ORIGIN, so `PYTHONPATH=<build>/python python -c "import tearcloth"` works.
# Wheel (scikit-build-core, SKBUILD defined): both are installed, in install
# component "python", into the wheel's platlib root.

# The interpreter first, so that pybind11 (FindPython mode) and the Python
# tests use the same one.
find_package(Python COMPONENTS Interpreter Development.Module)

find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND AND Python_Interpreter_FOUND)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -m pybind11 --cmakedir
    OUTPUT_VARIABLE _tc_pybind11_dir
    OUTPUT_STRIP_TRAILING_WHITESPACE
    RESULT_VARIABLE _tc_pybind11_rc
    ERROR_QUIET)
  if(_tc_pybind11_rc EQUAL 0 AND EXISTS "${_tc_pybind11_dir}")
    find_package(pybind11 CONFIG QUIET PATHS "${_tc_pybind11_dir}" NO_DEFAULT_PATH)
  endif()
endif()
if(NOT pybind11_FOUND OR NOT Python_FOUND)
  message(WARNING "pybind11 or the Python development files were not found: the Python module is not built "
                  "(pip install pybind11, or set pybind11_DIR)")
  return()
endif()
message(STATUS "tearcloth: Python module with pybind11 ${pybind11_VERSION} for ${Python_EXECUTABLE}")

set(TC_PYTHON_MODULE_DIR "${CMAKE_BINARY_DIR}/python" CACHE INTERNAL "Folder of the built tearcloth Python module")
set(TC_PYTHON_EXECUTABLE "${Python_EXECUTABLE}" CACHE INTERNAL "The interpreter the Python module is built for")

pybind11_add_module(tearcloth_py MODULE tearcloth_py.cpp)
target_link_libraries(tearcloth_py PRIVATE tearcloth)
# the desc fields' one table (keyword names and kinds), from the C layer
target_include_directories(tearcloth_py PRIVATE ${PROJECT_SOURCE_DIR}/capi/src)
if(APPLE)
  set(_tc_origin "@loader_path")
else()
  set(_tc_origin "$ORIGIN")
endif()
set_target_properties(tearcloth_py PROPERTIES
  OUTPUT_NAME tearcloth
  LIBRARY_OUTPUT_DIRECTORY "${TC_PYTHON_MODULE_DIR}"
  RUNTIME_OUTPUT_DIRECTORY "${TC_PYTHON_MODULE_DIR}"
  # Only $ORIGIN, in the build tree too: the module must find the library
  # copied beside it, exactly as it does once installed.
  BUILD_WITH_INSTALL_RPATH ON
  INSTALL_RPATH "${_tc_origin}")
foreach(_cfg ${CMAKE_CONFIGURATION_TYPES})
  string(TOUPPER ${_cfg} _cfg)
  set_target_properties(tearcloth_py PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY_${_cfg} "${TC_PYTHON_MODULE_DIR}"
    RUNTIME_OUTPUT_DIRECTORY_${_cfg} "${TC_PYTHON_MODULE_DIR}")
endforeach()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tearcloth_py PRIVATE -Wall -Wextra)
endif()

# The library beside the module, under the name the module's loader looks for
# (the SONAME, libtearcloth.so.1, on ELF; the DLL on Windows). The module is
# relinked whenever the library changes, so the copy follows it.
if(WIN32)
  set(_tc_lib_name "$<TARGET_FILE_NAME:tearcloth>")
else()
  set(_tc_lib_name "$<TARGET_SONAME_FILE_NAME:tearcloth>")
endif()
add_custom_command(TARGET tearcloth_py POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different "$<TARGET_FILE:tearcloth>" "${TC_PYTHON_MODULE_DIR}/${_tc_lib_name}"
  COMMENT "Copying the tearcloth library beside the Python module"
  VERBATIM)

if(DEFINED SKBUILD)
  # Wheel layout: site-packages/tearcloth.<abi>.so and site-packages/libtearcloth.so.1
  # (one real file, no symlinks: wheels cannot hold links). Only component
  # "python" goes into the wheel (pyproject.toml: install.components), so the
  # root project's lib/ and include/ rules stay out of site-packages.
  install(TARGETS tearcloth_py
    LIBRARY DESTINATION . COMPONENT python
    RUNTIME DESTINATION . COMPONENT python)
  install(FILES "${TC_PYTHON_MODULE_DIR}/${_tc_lib_name}" DESTINATION . COMPONENT python)
endif()
