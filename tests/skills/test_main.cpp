// Catch2 main of the skill library tests.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
