# C API contract tests: a pure consumer of the public header tearcloth.h,
# linked only to the shared plugin. The backend comes from the environment
# variable TC_TEST_BACKEND ("cpu", the default, or "cuda").

# std::thread (the per-thread tc_last_error and the threading rules).
find_package(Threads REQUIRED)

add_executable(capi_tests
  test_main.cpp
  test_library.cpp
  test_context.cpp
  test_handles.cpp
  test_grid.cpp
  test_mesh.cpp
  test_mesh_reorder.cpp
  test_desc.cpp
  test_step.cpp
  test_context_step.cpp
  test_pins.cpp
  test_colliders.cpp
  test_heat.cpp
  test_readback.cpp
  test_mapped_buffers.cpp
  test_render_targets.cpp
  test_cut.cpp
  test_regressions.cpp
  test_extremes.cpp)
target_include_directories(capi_tests PRIVATE ${TC_CATCH2_DIR})
target_link_libraries(capi_tests PRIVATE tearcloth Threads::Threads)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(capi_tests PRIVATE -Wall -Wextra)
endif()
# A CUDA-aware host's view of tc_cloth_map_buffers: the test reads the
# device data back with its own CUDA runtime.
if(TARGET CUDA::cudart_static)
  target_link_libraries(capi_tests PRIVATE CUDA::cudart_static)
  target_compile_definitions(capi_tests PRIVATE TC_TEST_CUDART)
endif()
add_test(NAME capi_tests COMMAND capi_tests)

# The header must compile as strict C99 with every warning an error.
add_executable(capi_c99_check header_c99.c)
set_source_files_properties(header_c99.c PROPERTIES LANGUAGE C)
set_target_properties(capi_c99_check PROPERTIES
  C_STANDARD 99
  C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF
  LINKER_LANGUAGE C)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(header_c99.c PROPERTIES
    COMPILE_OPTIONS "-Wall;-Wextra;-pedantic;-Werror")
endif()
target_link_libraries(capi_c99_check PRIVATE tearcloth)
add_test(NAME capi_c99_check COMMAND capi_c99_check)
