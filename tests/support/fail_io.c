/* LD_PRELOAD shim of the file tests (tests/files): file-system faults on demand, in a real `segue`
 * process, without a special mount. Every variable is optional; without any, plain libc.
 *   SEGUE_TEST_RENAME_TO=TEXT      act on rename()/renameat2() onto a path containing TEXT ...
 *   SEGUE_TEST_RENAME_AT=N         ... the Nth such call (default 1), which SEGUE_TEST_RENAME_DO
 *                                  says: kill (do it, then SIGKILL the process: a kill between
 *                                  renames), fail (return -1, EIO, without renaming),
 *                                  sleep_before or sleep_after (SEGUE_TEST_RENAME_SECONDS, default
 *                                  2: a slow commit, for a signal or a concurrent writer)
 *   SEGUE_TEST_NO_EXCHANGE=1       renameat2() with RENAME_EXCHANGE fails with EINVAL, as on a file
 *                                  system without it
 *   SEGUE_TEST_WRITE_LIMIT=N       write() to regular files fails with ENOSPC once N bytes have
 *                                  been written to them in total (a disk that fills up)
 *   SEGUE_TEST_FREE_BYTES=N        statvfs() reports N bytes available (f_bavail) */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

static void *next(const char *name) {
   return dlsym(RTLD_NEXT, name);
}

enum action { none, kill_after, fail_it, sleep_before, sleep_after };

static enum action rename_action(const char *to) {
   static int  matches;
   const char *text = getenv("SEGUE_TEST_RENAME_TO");
   if (text == NULL || strstr(to, text) == NULL)
      return none;
   const char *at = getenv("SEGUE_TEST_RENAME_AT");
   if (++matches != (at != NULL ? atoi(at) : 1))
      return none;
   const char *what = getenv("SEGUE_TEST_RENAME_DO");
   if (what == NULL || strcmp(what, "kill") == 0)
      return kill_after;
   if (strcmp(what, "fail") == 0)
      return fail_it;
   return strcmp(what, "sleep_before") == 0 ? sleep_before : sleep_after;
}

static void pause_for_test(void) {
   const char *seconds = getenv("SEGUE_TEST_RENAME_SECONDS");
   sleep(seconds != NULL ? (unsigned)atoi(seconds) : 2u);
}

/* Around one rename: what the environment asks for; the rename's result. */
static int around(enum action action, int (*rename_it)(const void *), const void *call) {
   if (action == fail_it) {
      errno = EIO;
      return -1;
   }
   if (action == sleep_before)
      pause_for_test();
   const int result = rename_it(call);
   const int error = errno;
   if (action == kill_after && result == 0)
      kill(getpid(), SIGKILL);
   if (action == sleep_after)
      pause_for_test();
   errno = error;
   return result;
}

struct rename_call {
   const char *from, *to;
   int         from_dir, to_dir;
   unsigned    flags;
};

static int real_rename(const void *call) {
   const struct rename_call *c = call;
   int (*real)(const char *, const char *);
   void *symbol = next("rename");
   memcpy(&real, &symbol, sizeof symbol); /* ISO C has no object-to-function cast */
   return real(c->from, c->to);
}

static int real_renameat2(const void *call) {
   const struct rename_call *c = call;
   int (*real)(int, const char *, int, const char *, unsigned);
   void *symbol = next("renameat2");
   memcpy(&real, &symbol, sizeof symbol);
   return real(c->from_dir, c->from, c->to_dir, c->to, c->flags);
}

int rename(const char *from, const char *to) {
   const struct rename_call call = {from, to, 0, 0, 0};
   return around(rename_action(to), real_rename, &call);
}

int renameat2(int from_dir, const char *from, int to_dir, const char *to, unsigned flags) {
   if ((flags & RENAME_EXCHANGE) != 0 && getenv("SEGUE_TEST_NO_EXCHANGE") != NULL) {
      errno = EINVAL;
      return -1;
   }
   const struct rename_call call = {from, to, from_dir, to_dir, flags};
   return around(rename_action(to), real_renameat2, &call);
}

ssize_t write(int fd, const void *data, size_t size) {
   ssize_t (*real)(int, const void *, size_t);
   void *symbol = next("write");
   memcpy(&real, &symbol, sizeof symbol);
   static unsigned long long written;
   const char               *limit_text = getenv("SEGUE_TEST_WRITE_LIMIT");
   struct stat               st;
   if (limit_text == NULL || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
      return real(fd, data, size);
   const unsigned long long limit = strtoull(limit_text, NULL, 10);
   if (written >= limit) {
      errno = ENOSPC;
      return -1;
   }
   if (size > limit - written) /* a short write up to the limit, as a filling disk gives */
      size = (size_t)(limit - written);
   const ssize_t n = real(fd, data, size);
   if (n > 0)
      written += (unsigned long long)n;
   return n;
}

int statvfs(const char *path, struct statvfs *out) {
   int (*real)(const char *, struct statvfs *);
   void *symbol = next("statvfs");
   memcpy(&real, &symbol, sizeof symbol);
   const int   result = real(path, out);
   const char *free_text = getenv("SEGUE_TEST_FREE_BYTES");
   if (result == 0 && free_text != NULL && out->f_frsize > 0)
      out->f_bavail = (fsblkcnt_t)(strtoull(free_text, NULL, 10) / out->f_frsize);
   return result;
}
