// The Catch2 main of test_coupling (its own main, so that an MPI initialisation can be added here
// when the coupling tests need one).
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
