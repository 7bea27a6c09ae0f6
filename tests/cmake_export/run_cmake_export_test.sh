#!/usr/bin/env bash
# Installs the SDK into a temporary prefix, builds the out-of-tree example
# plugin against it, runs its conformance suite, and checks that the installed
# `surfscout plugins` lists it.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir/tests/cmake_export/uniform_sampler" -B "$work/build" -G Ninja \
      -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
ctest --test-dir "$work/build" --output-on-failure
plugin_dir=$(dirname "$(find "$work/build" -name 'libuniform_sampler.so' | head -1)")
SURFSCOUT_PLUGIN_PATH="$plugin_dir" "$work/prefix/bin/surfscout" plugins > "$work/plugins.txt"
grep -q "uniform - Uniform random samples" "$work/plugins.txt" \
  || { echo "installed surfscout plugins does not list the example plugin"; cat "$work/plugins.txt"; exit 1; }
grep -q "attempts_per_node" "$work/plugins.txt"
echo "cmake_export: example plugin built against the installed SDK and passed its conformance suite"
