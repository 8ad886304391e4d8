# The libFuzzer target over the C API (TC_FUZZ=ON, Clang): scripts/run_fuzz.sh
# builds it with AddressSanitizer and UndefinedBehaviorSanitizer and runs it
# from the seed corpus in corpus/.
add_executable(fuzz_capi fuzz_capi.cpp)
target_link_libraries(fuzz_capi PRIVATE tearcloth_static)
target_link_options(fuzz_capi PRIVATE -fsanitize=fuzzer)
