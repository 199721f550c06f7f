#!/bin/sh
# The plugin author's path, end to end (run by ctest; docs/writing-a-skill.md):
#   1. install the SDK from BUILD_DIR into a temporary prefix,
#   2. configure and build TEMPLATE_DIR (samples/skill_template) against it with find_package(segue),
#   3. build the same source with pkg-config only (no CMake package),
#   4. run the installed `segue check-plugin` on the plugin: every check must pass,
#   5. load it in a task: `segue plugins` lists it from SEGUE_PLUGIN_PATH, and `segue validate`
#      accepts the template's task manifest (when this segue has a validate command).
# usage: authors_path.sh BUILD_DIR TEMPLATE_DIR
set -eu
build_dir=$1
template_dir=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/segue-authors-path.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
step() { printf '\n== %s\n' "$*"; }

step "install the SDK to $prefix"
cmake --install "$build_dir" --prefix "$prefix" > "$work/install.log" ||
   { cat "$work/install.log"; exit 1; }
segue=$prefix/bin/segue
test -x "$segue"
test -f "$prefix/lib/cmake/segue/segueConfig.cmake"
test -f "$prefix/lib/cmake/segue/segueConfigVersion.cmake"
test -f "$prefix/lib/pkgconfig/segue.pc"
test -x "$prefix/libexec/segue/segue-check-child"
test -f "$prefix/libexec/segue/libsegue_alloc_counter.so"

step "build the template with find_package(segue CONFIG)"
cmake -S "$template_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" > "$work/configure.log" ||
   { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
plugin=$work/build/libreach_skill.so
test -f "$plugin"

step "build the template with pkg-config only"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
pkg-config --exists segue
# shellcheck disable=SC2046  # word splitting of the flags is intended
c++ $(pkg-config --cflags segue) $(pkg-config --variable=plugin_cxxflags segue) -shared \
   -o "$work/libreach_pc.so" "$template_dir/src/reach_skill.cpp" \
   $(pkg-config --variable=plugin_ldflags segue)

step "segue check-plugin (installed) on both builds"
"$segue" check-plugin "$plugin" --only-failed
"$segue" check-plugin "$work/libreach_pc.so" --only-failed

step "load it: segue plugins from SEGUE_PLUGIN_PATH"
SEGUE_PLUGIN_PATH=$work/build "$segue" plugins > "$work/plugins.txt"
grep -q "org.example.reach" "$work/plugins.txt" || { cat "$work/plugins.txt"; exit 1; }
echo "segue plugins lists org.example.reach"

if "$segue" help validate > /dev/null 2>&1; then
   step "load it in a task: segue validate $template_dir/task.json"
   SEGUE_PLUGIN_PATH=$work/build "$segue" validate "$template_dir/task.json"
else
   echo "segue has no validate command: skipped loading the template's task"
fi
step "author's path OK"
