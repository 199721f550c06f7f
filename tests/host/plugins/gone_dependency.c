/* A dependency of the rogue test library libsegue_rogue_gone_dependency.so, built into a folder
 * that is on no loader path, so that loading the rogue fails the way a missing runtime library
 * does on a user's machine. */
double segue_test_gone_value(void);
double segue_test_gone_value(void) {
   return 0.0;
}
