# Render targets in real graphics buffers: an OpenGL buffer in a headless EGL
# context and Vulkan memory exported as a file descriptor, read back by their
# own APIs (test_interop.cpp). Built where the CUDA toolkit and the EGL, GL and
# Vulkan headers are (the system's, or TC_DEPS_DIR/gfx/root from
# scripts/prepare_device_deps.sh); the drivers are loaded at run time, so the
# binary links to no graphics library and says SKIPPED where one is missing.
set(_tc_gfx_hint ${TC_DEPS_DIR}/gfx/root/usr/include)
find_path(TC_VULKAN_INCLUDE_DIR vulkan/vulkan.h HINTS ${_tc_gfx_hint})
find_path(TC_EGL_INCLUDE_DIR EGL/egl.h HINTS ${_tc_gfx_hint})
find_path(TC_GLCOREARB_INCLUDE_DIR GL/glcorearb.h HINTS ${_tc_gfx_hint})
if(NOT TARGET CUDA::cudart_static OR NOT TC_VULKAN_INCLUDE_DIR OR NOT TC_EGL_INCLUDE_DIR OR NOT TC_GLCOREARB_INCLUDE_DIR)
  message(STATUS "tearcloth: interop_tests not built (needs CUDA and the EGL, GL and Vulkan headers)")
  return()
endif()
find_package(Threads REQUIRED)
add_executable(interop_tests test_interop.cpp)
target_include_directories(interop_tests PRIVATE ${TC_CATCH2_DIR} ${CMAKE_SOURCE_DIR}/tests/capi
                           ${TC_VULKAN_INCLUDE_DIR} ${TC_EGL_INCLUDE_DIR} ${TC_GLCOREARB_INCLUDE_DIR})
target_link_libraries(interop_tests PRIVATE tearcloth CUDA::cudart_static Threads::Threads ${CMAKE_DL_LIBS})
add_test(NAME interop_tests COMMAND interop_tests)
