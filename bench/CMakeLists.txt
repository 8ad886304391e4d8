# tearcloth_bench: the paper's Table 2 scenes and a scale sweep, per phase,
# against the hardware's floors. It reads the native core's timings, so it
# links the static library rather than the plugin.
find_path(TC_JSON_DIR nlohmann/json.hpp PATHS ${TC_DEPS_DIR} /usr/include NO_DEFAULT_PATH)
find_path(TC_BENCH_CLI11_DIR CLI/CLI.hpp PATHS ${TC_DEPS_DIR} /usr/include NO_DEFAULT_PATH)
if(NOT TC_JSON_DIR OR NOT TC_BENCH_CLI11_DIR OR NOT TARGET tc_sample_support)
  message(WARNING "tearcloth: not building tearcloth_bench (needs nlohmann/json.hpp, CLI11 and the sample's support library)")
  return()
endif()
get_filename_component(TC_BENCH_SCENES ${PROJECT_SOURCE_DIR}/../shared/scenes ABSOLUTE)
add_executable(tearcloth_bench
  bench_main.cpp
  bench_scenes.cpp)
target_include_directories(tearcloth_bench PRIVATE ${TC_JSON_DIR} ${TC_BENCH_CLI11_DIR})
target_link_libraries(tearcloth_bench PRIVATE tearcloth_static tc_sample_support)
target_compile_definitions(tearcloth_bench PRIVATE TC_BENCH_SCENES_DIR="${TC_BENCH_SCENES}")

# tearcloth_soak: tearing, pulls and cuts for many frames through the C API,
# the invariants after every frame (a small run is a test: tests/CMakeLists.txt).
add_executable(tearcloth_soak soak_main.cpp)
target_include_directories(tearcloth_soak PRIVATE ${TC_BENCH_CLI11_DIR})
target_link_libraries(tearcloth_soak PRIVATE tearcloth tc_sample_support)
target_compile_definitions(tearcloth_soak PRIVATE TC_BENCH_SCENES_DIR="${TC_BENCH_SCENES}")
