/* LD_PRELOAD shim of the checkpoint tests: a real interruption of `segue train`, at a known point.
 * Every file segue writes is renamed into place (write_file_atomically); after the Nth successful
 * rename() onto a path ending in $SEGUE_TEST_KILL_RENAME_TO (N = $SEGUE_TEST_KILL_AT_RENAME), the
 * process kills itself with SIGKILL: that checkpoint is complete on disk, and nothing after it
 * runs (no destructor, no exit handler, no other write). Without both variables: plain rename(). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int ends_with(const char *text, const char *suffix) {
   const size_t n = strlen(text), m = strlen(suffix);
   return m <= n && strcmp(text + n - m, suffix) == 0;
}

int rename(const char *from, const char *to) {
   static int (*real_rename)(const char *, const char *);
   static int renames;
   if (real_rename == NULL) {
      void *symbol = dlsym(RTLD_NEXT, "rename");
      memcpy(&real_rename, &symbol, sizeof symbol); /* ISO C has no object-to-function cast */
   }
   const int   result = real_rename(from, to);
   const char *suffix = getenv("SEGUE_TEST_KILL_RENAME_TO");
   const char *at = getenv("SEGUE_TEST_KILL_AT_RENAME");
   if (result == 0 && suffix != NULL && at != NULL && ends_with(to, suffix) &&
       ++renames >= atoi(at))
      kill(getpid(), SIGKILL);
   return result;
}
