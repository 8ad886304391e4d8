# pytest integration tests of the `tearcloth` Python module, run against the
# module of this build tree (bindings/python puts it in TC_PYTHON_MODULE_DIR).
# The backend comes from TC_TEST_BACKEND ("cpu" default, or "cuda"), read by
# conftest.py from the environment ctest runs in.
if(NOT TARGET tearcloth_py)
  message(STATUS "tearcloth: the Python module is not built, so the Python tests are not registered")
  return()
endif()

set(_tc_python "${TC_PYTHON_EXECUTABLE}")
if(NOT _tc_python)
  find_package(Python COMPONENTS Interpreter REQUIRED)
  set(_tc_python "${Python_EXECUTABLE}")
endif()

add_test(NAME python_tests
  COMMAND "${_tc_python}" -m pytest -q -p no:cacheprovider "${CMAKE_CURRENT_SOURCE_DIR}")
set_tests_properties(python_tests PROPERTIES
  ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:tearcloth_py>;PYTHONDONTWRITEBYTECODE=1"
  LABELS "python"
  TIMEOUT 300)
