#!/usr/bin/env bash
# Installs the SDK into a temporary prefix, builds the two out-of-tree example
# plugins against it (a sampler and a planner), runs their conformance
# suites, checks that the installed `surfscout plugins` lists them, and runs
# an exploration with the planner growing its trees with the sampler.
set -euo pipefail
build_dir=$1
source_dir=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
plugin_dirs=()
for example in uniform_sampler nearest_frontier; do
  cmake -S "$source_dir/tests/cmake_export/$example" -B "$work/$example" -G Ninja \
        -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" > "$work/configure.log" \
    || { cat "$work/configure.log"; exit 1; }
  cmake --build "$work/$example" > "$work/build.log" || { cat "$work/build.log"; exit 1; }
  ctest --test-dir "$work/$example" --output-on-failure
  plugin_dirs+=("$(dirname "$(find "$work/$example" -name "lib$example.so" | head -1)")")
done
export SURFSCOUT_PLUGIN_PATH
SURFSCOUT_PLUGIN_PATH=$(IFS=:; echo "${plugin_dirs[*]}")
"$work/prefix/bin/surfscout" plugins > "$work/plugins.txt"
for want in "uniform - Uniform random samples" "attempts_per_node" \
            "nearest_frontier - Frontier-based exploration" "view_distance_m"; do
  grep -q "$want" "$work/plugins.txt" \
    || { echo "installed surfscout plugins lacks '$want'"; cat "$work/plugins.txt"; exit 1; }
done

# Both example plugins in one run on the quick scene, chosen by name in YAML.
cat > "$work/explore.yaml" <<YAML
seed: 2
scene:
  mesh: builtin:quick
run:
  max_time_s: 1800
planner:
  type: nearest_frontier
  sampler:
    type: uniform
YAML
"$work/prefix/bin/surfscout" run "$work/explore.yaml" --out "$work/run" --no-progress \
  > "$work/run.log" 2>&1 || { tail -20 "$work/run.log"; exit 1; }
python3 - "$work/run/metrics.json" <<'PY'
import json, sys
m = json.load(open(sys.argv[1]))
if m["planner"] != "nearest_frontier": sys.exit(f"FAIL: planner {m['planner']}")
if m["collisions"] != 0: sys.exit(f"FAIL: {m['collisions']} audited collisions")
if m["terminated_by"] != "explored_fraction":
    sys.exit(f"FAIL: stopped by {m['terminated_by']}: {m['termination_message']}")
print(f"nearest_frontier + uniform on quick: {100 * m['explored_free_fraction']:.1f} % explored, "
      f"{100 * m['surface_coverage']:.1f} % coverage, {m['completion_time_s']:.0f} s simulated")
PY
echo "cmake_export: example plugins built against the installed SDK, passed their conformance suites and explored quick"
