# Test suites. Each suite picks its backend from the environment variable
# TC_TEST_BACKEND ("cpu", the default, or "cuda"), so that the same suites run
# on a machine without a GPU and on a real GPU (scripts/gpu_validate.sh).

# GoogleTest: the system's, or sources in TC_DEPS_DIR/googletest.
find_package(GTest QUIET)
if(NOT GTest_FOUND AND EXISTS ${TC_DEPS_DIR}/googletest/CMakeLists.txt)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  add_subdirectory(${TC_DEPS_DIR}/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  add_library(GTest::gtest ALIAS gtest)
  add_library(GTest::gtest_main ALIAS gtest_main)
  set(GTest_FOUND TRUE)
endif()

find_path(TC_EIGEN_DIR Eigen/Sparse PATHS ${TC_DEPS_DIR}/eigen3 /usr/include/eigen3 NO_DEFAULT_PATH)
find_path(TC_CATCH2_DIR catch2/catch.hpp PATHS ${TC_DEPS_DIR} /usr/include NO_DEFAULT_PATH)

# The paper's scenes (irregular cloth meshes), beside the checkout by default.
get_filename_component(TC_SCENES_DEFAULT ${CMAKE_SOURCE_DIR}/../shared/scenes ABSOLUTE)
set(TC_SCENES_DIR ${TC_SCENES_DEFAULT} CACHE PATH "Folder with the scene meshes cloth_*.obj")

if(GTest_FOUND AND TC_EIGEN_DIR)
  add_subdirectory(native)
  add_subdirectory(remesh)
else()
  message(WARNING "GoogleTest or Eigen not found: native tests are not built")
endif()
if(TC_CATCH2_DIR)
  add_subdirectory(capi)
  add_subdirectory(interop)
else()
  message(WARNING "Catch2 not found: C API tests are not built")
endif()
if(TC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(TC_FUZZ)
  add_subdirectory(fuzz)
endif()
# A short soak through the C API (bench/soak_main.cpp): 300 frames of tearing,
# pulls and cuts on the 2.8k-face scene, the invariants after every frame.
if(TARGET tearcloth_soak AND EXISTS ${TC_SCENES_DIR}/cloth_2822.obj)
  add_test(NAME soak_small COMMAND tearcloth_soak --scene ${TC_SCENES_DIR}/cloth_2822.obj --frames 300 --threads 2)
endif()

# The getting-started program: a knife dragged a segment a frame parts a
# hanging cloth in two (sample_host/hello.c exits 1 otherwise).
if(TARGET tearcloth_hello)
  add_test(NAME hello_c COMMAND tearcloth_hello ${CMAKE_BINARY_DIR}/hello.obj)
endif()

# The Unity package without Unity: compiled against stubs of the UnityEngine
# members it uses, then its behaviour and sample run over them against this
# build's library (tests/unity_check/check.sh).
find_program(TC_MCS_FOR_UNITY mcs)
find_program(TC_MONO_FOR_UNITY mono)
if(TC_BUILD_CSHARP AND TC_MCS_FOR_UNITY AND TC_MONO_FOR_UNITY)
  add_test(NAME unity_check COMMAND sh ${CMAKE_SOURCE_DIR}/tests/unity_check/check.sh)
  set_tests_properties(unity_check PROPERTIES ENVIRONMENT "TEARCLOTH_LIB_DIR=$<TARGET_FILE_DIR:tearcloth>")
endif()
