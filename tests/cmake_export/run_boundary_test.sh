#!/usr/bin/env bash
# The SDK boundary, as an out-of-tree plugin author meets it: the installed
# SDK holds only the sdk and testing headers, and a plugin that reaches for
# the referee (tests/cmake_export/boundary) fails to build through
# surfscout_add_plugin(), by its include or by its link, with that reason.
#   run_boundary_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
headers=$(cd "$work/prefix/include/surfscout" && ls | tr '\n' ' ')
[ "$headers" = "sdk testing " ] || fail "installed headers: $headers (expected sdk and testing only)"

expect_build_failure() {
  local case_name=$1 reason=$2
  cmake -S "$source_dir/tests/cmake_export/boundary" -B "$work/$case_name" -G Ninja \
        -DCMAKE_PREFIX_PATH="$work/prefix" -DBOUNDARY_CASE="$case_name" \
        > "$work/$case_name.configure.log" 2>&1 \
    || { cat "$work/$case_name.configure.log"; fail "$case_name: configuring failed"; }
  if cmake --build "$work/$case_name" > "$work/$case_name.build.log" 2>&1; then
    fail "$case_name: a plugin reaching past the SDK built"
  fi
  grep -q "$reason" "$work/$case_name.build.log" \
    || { cat "$work/$case_name.build.log"; fail "$case_name: failed, but not with '$reason'"; }
  echo "$case_name: does not build ($reason)"
}
expect_build_failure includes_ground_truth "surfscout/eval/ground_truth.hpp: No such file or directory"
expect_build_failure declares_ground_truth "undefined reference to \`surfscout::areaInBox"
echo "boundary: the installed SDK holds sdk and testing headers only; plugins cannot reach the referee"
