# Cut (remesh) tests: patterns one by one, invariants after random cuts,
# exact geometry, the paper's scene 16, CPU against GPU.
add_executable(remesh_tests
  test_cut_basic.cpp
  test_face_patterns.cpp
  test_cut_properties.cpp
  test_cut_simulation.cpp
  test_cut_parity.cpp
  test_tear.cpp
  test_strokes.cpp
  test_cut_quality.cpp
  test_heat.cpp
  test_tether_repair.cpp
  test_host_waits.cpp
  test_step_cloths_drag.cpp
  test_out_of_memory.cpp
  test_knife_boxes.cpp)
target_include_directories(remesh_tests PRIVATE ${TC_EIGEN_DIR})
target_link_libraries(remesh_tests PRIVATE tearcloth_static GTest::gtest GTest::gtest_main)
target_compile_definitions(remesh_tests PRIVATE TC_SCENES_DIR="${TC_SCENES_DIR}")
add_test(NAME remesh_tests COMMAND remesh_tests)
