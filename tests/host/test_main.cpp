// Catch2 main of the host tests. Their heap counter is the tests' one (tests/support), linked in
// and exported (ENABLE_EXPORTS), so allocations made inside dlopen'ed plugins are counted too.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
