// test_main.cpp - Catch2's main for the C API contract tests (capi_tests).
//
// Every test that makes a context uses the backend named by the environment
// variable TC_TEST_BACKEND ("cpu", the default, or "cuda").
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
