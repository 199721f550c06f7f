#!/bin/sh
# A relocated install with the build tree gone (run by ctest, label "install"):
#   1. install BUILD_DIR into a temporary prefix P (not the one it was configured for);
#   2. hide the source and build trees (a private mount namespace with an empty tmpfs over each:
#      needs root, as in CI; otherwise the test is skipped, exit 77);
#   3. from P alone: `segue plugins` finds every bundled skill in P/lib/segue/plugins and searches
#      neither tree; a copy of the pick-and-place task trains and runs; `segue check-plugin` runs
#      its children from P/libexec, and so does an isolated skill (segue-skill-host); an out-of-tree program built with find_package(segue) from P
#      loads the same task and model and ends on the same joint values as `segue run`;
#   4. samples/embedding (segue::Controller in a 1 kHz loop) builds against P and runs the task.
# usage: relocated_install.sh BUILD_DIR SOURCE_DIR
set -eu
build_dir=$(cd "$1" && pwd)
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/segue-install.XXXXXX")
trap 'rm -rf "$work"' EXIT

if [ "$(id -u)" -ne 0 ] || ! unshare -m true 2> /dev/null; then
   echo "relocated_install: needs root and unshare -m to hide the build tree: skipped"
   exit 77
fi

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log" ||
   { cat "$work/install.log"; exit 1; }
cp -r "$source_dir/samples/pick_and_place" "$work/task"
cp -r "$source_dir/tests/install/embed" "$work/embed"
cp -r "$source_dir/samples/embedding" "$work/control_loop"
cp "$source_dir/tests/install/from_prefix.sh" "$work/"

# The trees may be nested (build/ inside the source tree): hide the build tree first.
unshare -m sh -c '
   mount -t tmpfs none "$1" && mount -t tmpfs none "$2" && test -z "$(ls -A "$2")" &&
   exec sh "$3/from_prefix.sh" "$3" "$1" "$2"' \
   sh "$build_dir" "$source_dir" "$work"
