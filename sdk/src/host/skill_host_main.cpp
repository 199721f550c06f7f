// segue-skill-host LIBRARY ID HOST_PID: the child process of one isolated skill
// (segue/host/isolation.hpp). fd 3 is its control socket, fd 4 the memory block it shares with the
// host.
#include <segue/host/isolation.hpp>

#include <cstdio>
#include <cstdlib>

int main(int argc, char **argv) {
   if (argc != 4) {
      std::fprintf(stderr, "usage: segue-skill-host LIBRARY ID HOST_PID (started by a Segue host, "
                           "with fd 3 and 4 set up; not run by hand)\n");
      return 2;
   }
   return segue::host::skill_host_main(argv[1], argv[2], std::atol(argv[3]), 3, 4);
}
