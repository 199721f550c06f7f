#!/bin/sh
# A plain-C plugin against the ABI-only package (run by ctest, label "install"; samples/c_plugin):
#   1. install BUILD_DIR into a temporary prefix;
#   2. configure samples/c_plugin with find_package(segue COMPONENTS abi) where every dependency of
#      the SDK is disabled (CMAKE_DISABLE_FIND_PACKAGE_<dep>: a find_dependency of it would fail),
#      and the trace of segueConfig.cmake shows no find_dependency / pkg_check_modules; build it;
#   3. build the same source with `pkg-config segue-abi` and cc -std=c11 -Wall -Wextra -Wpedantic
#      -Werror (segue-abi.pc requires nothing);
#   4. run the installed `segue check-plugin` on both builds: every check passes;
#   5. the package's components: abi then sdk in one project, and an unknown component refused.
# usage: c_plugin.sh BUILD_DIR SOURCE_DIR
set -eu
build_dir=$(cd "$1" && pwd)
source_dir=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/segue-c-plugin.XXXXXX")
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
segue=$prefix/bin/segue
step() { printf '\n== %s\n' "$*"; }
run_logged() { # LOG COMMAND...: the log is shown only when the command fails
   log=$1
   shift
   "$@" > "$log" 2>&1 || { cat "$log"; echo "FAIL: $*"; exit 1; }
}
unset SEGUE_PLUGIN_PATH SEGUE_CHECK_CHILD SEGUE_ALLOC_COUNTER

step "install the SDK to $prefix"
run_logged "$work/install.log" cmake --install "$build_dir" --prefix "$prefix"
for f in lib/cmake/segue/segueAbiTargets.cmake lib/cmake/segue/segueTargets.cmake \
   lib/pkgconfig/segue-abi.pc lib/pkgconfig/segue.pc; do
   test -f "$prefix/$f" || { echo "FAIL: $f not installed"; exit 1; }
done

step "find_package(segue COMPONENTS abi) with the SDK's dependencies disabled"
cp -r "$source_dir/samples/c_plugin" "$work/c_plugin"
config=$prefix/lib/cmake/segue/segueConfig.cmake
run_logged "$work/configure.log" cmake -S "$work/c_plugin" -B "$work/build" \
   -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
   -DCMAKE_DISABLE_FIND_PACKAGE_Eigen3=ON -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON \
   -DCMAKE_DISABLE_FIND_PACKAGE_fmt=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON \
   -DCMAKE_DISABLE_FIND_PACKAGE_Threads=ON -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON \
   -DCMAKE_DISABLE_FIND_PACKAGE_PkgConfig=ON \
   --trace-expand --trace-source="$config"
if grep -E '(find_dependency|find_package|pkg_check_modules)\(' "$work/configure.log" |
   grep -F "$config"; then
   echo "FAIL: segueConfig.cmake looks for another package with COMPONENTS abi (above)"
   exit 1
fi
grep -q "include(.*segueAbiTargets.cmake" "$work/configure.log" ||
   { echo "FAIL: the trace does not show segueAbiTargets.cmake included"; exit 1; }
if grep -q "include(.*/segueTargets.cmake" "$work/configure.log"; then
   echo "FAIL: COMPONENTS abi included the SDK's targets"
   exit 1
fi
echo "segueConfig.cmake (COMPONENTS abi) found no other package"
run_logged "$work/build.log" cmake --build "$work/build" -j2
test -f "$work/build/libc_reach.so"

step "the same source with pkg-config segue-abi and cc -std=c11 -Wall -Wextra -Wpedantic -Werror"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
pkg-config --exists segue-abi
test -z "$(pkg-config --print-requires segue-abi)" || { echo "FAIL: segue-abi.pc has Requires"; exit 1; }
test -z "$(pkg-config --libs segue-abi)" || { echo "FAIL: segue-abi.pc has Libs"; exit 1; }
# shellcheck disable=SC2046  # word splitting of the flags is intended
cc -std=c11 -Wall -Wextra -Wpedantic -Werror $(pkg-config --cflags segue-abi) \
   $(pkg-config --variable=plugin_cflags segue-abi) -shared -o "$work/libc_reach_pc.so" \
   "$work/c_plugin/src/c_reach.c" $(pkg-config --variable=plugin_ldflags segue-abi)
# segue.pc's plugin_cflags are C-valid too (C++ has its own plugin_cxxflags).
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -Wpedantic -Werror -I"$prefix/include" \
   $(pkg-config --variable=plugin_cflags segue) -shared -o "$work/libc_reach_pc2.so" \
   "$work/c_plugin/src/c_reach.c" $(pkg-config --variable=plugin_ldflags segue)

step "segue check-plugin (installed) on both builds: every check passes"
for plugin in "$work/build/libc_reach.so" "$work/libc_reach_pc.so"; do
   "$segue" check-plugin "$plugin" > "$work/check.txt" 2>&1 || { cat "$work/check.txt"; exit 1; }
   if grep -E ': (FAILED|WARNING|SKIPPED|CRASHED|TIMEOUT)' "$work/check.txt"; then
      echo "FAIL: not every check of $plugin passed"
      exit 1
   fi
   grep -c ': PASSED' "$work/check.txt" | sed "s|^|$plugin: |; s|\$| checks passed|"
done

step "components: abi, then sdk, in one project; an unknown component refused"
mkdir "$work/components"
cat > "$work/components/CMakeLists.txt" << 'CMAKE'
cmake_minimum_required(VERSION 3.22)
project(components LANGUAGES C CXX)
find_package(segue CONFIG REQUIRED COMPONENTS abi)
if(NOT TARGET segue::abi OR TARGET segue::qp OR NOT COMMAND segue_add_skill_plugin)
  message(FATAL_ERROR "COMPONENTS abi: expected segue::abi and segue_add_skill_plugin only")
endif()
find_package(segue CONFIG REQUIRED)
if(NOT TARGET segue::qp OR NOT TARGET segue::sdk)
  message(FATAL_ERROR "no COMPONENTS after abi: expected the SDK's targets")
endif()
find_package(segue CONFIG QUIET COMPONENTS gui)
if(segue_FOUND)
  message(FATAL_ERROR "an unknown component was accepted")
endif()
message(STATUS "components OK: ${segue_NOT_FOUND_MESSAGE}")
CMAKE
run_logged "$work/components.log" cmake -S "$work/components" -B "$work/components-build" \
   -DCMAKE_PREFIX_PATH="$prefix"
grep "components OK" "$work/components.log"
step "plain-C plugin against the ABI-only package OK"
