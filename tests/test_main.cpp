// The Catch2 entry point: one translation unit defines main, the test files define cases.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
