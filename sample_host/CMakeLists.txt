# tearcloth_sample: a curtain pinned at two corners, stepped, timed, and
# written out as OBJ and PNG. Uses only the public header tearcloth.h, so it
# also builds on its own against an installed plugin:
#   cmake -S sample_host -B build-sample -DCMAKE_PREFIX_PATH=<prefix>
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.20)
  project(tearcloth_samples LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(tearcloth 1.4 CONFIG REQUIRED)
  set(TC_DEPS_DIR "" CACHE PATH "Optional folder with header-only dependencies")
  find_path(TC_STB_DIR stb_image_write.h PATHS ${TC_DEPS_DIR}/stb /usr/include/stb NO_DEFAULT_PATH)
  find_path(TC_TINYOBJ_DIR tiny_obj_loader.h PATHS ${TC_DEPS_DIR} /usr/include NO_DEFAULT_PATH)
  get_filename_component(_tc_root ${CMAKE_CURRENT_SOURCE_DIR}/.. ABSOLUTE)
else()
  set(_tc_root ${PROJECT_SOURCE_DIR})
endif()
find_path(TC_CLI11_DIR CLI/CLI.hpp PATHS ${TC_DEPS_DIR} /usr/include NO_DEFAULT_PATH)

set(_tc_sample_missing "")
if(NOT TC_STB_DIR)
  list(APPEND _tc_sample_missing "stb_image_write.h (TC_STB_DIR)")
endif()
if(NOT TC_TINYOBJ_DIR)
  list(APPEND _tc_sample_missing "tiny_obj_loader.h (TC_TINYOBJ_DIR)")
endif()
if(NOT TC_CLI11_DIR)
  list(APPEND _tc_sample_missing "CLI/CLI.hpp (TC_CLI11_DIR)")
endif()
if(_tc_sample_missing)
  message(WARNING "tearcloth: not building tearcloth_sample, missing: ${_tc_sample_missing}")
  return()
endif()

# OBJ input/output and the PNG renderer, shared by the samples and the bench.
add_library(tc_sample_support STATIC obj_io.cpp render_png.cpp)
target_include_directories(tc_sample_support PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR} ${TC_STB_DIR} ${TC_TINYOBJ_DIR} ${TC_CLI11_DIR})

add_executable(tearcloth_sample main.cpp)
target_link_libraries(tearcloth_sample PRIVATE tearcloth::tearcloth tc_sample_support)

# The paper's scene 16: a hanging cloth cut in six directions, as a picture.
add_executable(tearcloth_scene16 scene16.cpp)
target_link_libraries(tearcloth_scene16 PRIVATE tearcloth::tearcloth tc_sample_support)
get_filename_component(_tc_scenes ${_tc_root}/../shared/scenes ABSOLUTE)
target_compile_definitions(tearcloth_scene16 PRIVATE TC_SAMPLE_SCENES_DIR="${_tc_scenes}")
# The default scene, if the shared scenes sit next to the source tree.
target_compile_definitions(tearcloth_sample PRIVATE
  TC_SAMPLE_DEFAULT_SCENE="${_tc_scenes}/cloth_9022.obj")
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tearcloth_sample PRIVATE -Wall -Wextra)
endif()

# The getting-started program (docs/getting-started-c.md): C99, the public
# header only. Its run is a test: the dragged knife must leave two pieces.
add_executable(tearcloth_hello hello.c)
set_source_files_properties(hello.c PROPERTIES LANGUAGE C)
set_target_properties(tearcloth_hello PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(tearcloth_hello PRIVATE tearcloth::tearcloth)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(tearcloth_hello PRIVATE -Wall -Wextra -pedantic)
endif()
# OBJ to PNG, for the docs' pictures
add_executable(tearcloth_render_obj render_obj.cpp)
target_link_libraries(tearcloth_render_obj PRIVATE tc_sample_support)
