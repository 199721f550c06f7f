// segue-check-child: runs one conformance check on a plugin in this (disposable) process.
// Started by `segue check-plugin` (runner.cpp); see segue/conformance/child.hpp.
#include <segue/conformance/child.hpp>

int main(int argc, char **argv) {
   return segue::conformance::check_one_main(argc - 1, argv + 1);
}
