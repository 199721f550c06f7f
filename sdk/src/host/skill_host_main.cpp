// segue-skill-host LIBRARY ID: the child process of one isolated skill (segue/host/isolation.hpp).
// fd 3 is its control socket, fd 4 the memory block it shares with the host.
#include <segue/host/isolation.hpp>

#include <cstdio>

int main(int argc, char **argv) {
   if (argc != 3) {
      std::fprintf(stderr, "usage: segue-skill-host LIBRARY ID (started by a Segue host, with fd 3 "
                           "and 4 set up; not run by hand)\n");
      return 2;
   }
   return segue::host::skill_host_main(argv[1], argv[2], 3, 4);
}
