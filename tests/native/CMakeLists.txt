# Native core tests (GoogleTest): topology, element math, the solver against an
# independent direct solve, physics properties, backend parity, validation.
# Backend under test: env TC_TEST_BACKEND = cpu (default) or cuda.
add_executable(native_tests
  test_topology.cpp
  test_element_math.cpp
  test_solver_direct.cpp
  test_solver_physics.cpp
  test_backend_parity.cpp
  test_validation.cpp
  test_tethers.cpp
  test_frame_team.cpp
  test_bend_stencil.cpp
  test_exec_team.cpp
  test_step_cloths.cpp)
target_include_directories(native_tests PRIVATE ${TC_EIGEN_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(native_tests PRIVATE tearcloth_static GTest::gtest GTest::gtest_main)
add_test(NAME native_tests COMMAND native_tests)
