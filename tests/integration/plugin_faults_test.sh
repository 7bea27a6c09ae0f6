#!/usr/bin/env bash
# A plugin author's mistakes, seen from the command line:
#   conformance_args  surfscout-conformance refuses arguments it does not know
#                     instead of testing the built-in plugins, and a plugin name
#                     that a built-in library registers too
#   run_failure       a plugin throwing during a run: exit 3, the slot, plugin
#                     and call named, nothing written
#   plugin_path       a plugin path that does not load cleanly stops validate,
#                     run and plugins with exit 2, naming each library
# usage: plugin_faults_test.sh CASE SURFSCOUT CONFORMANCE TEST_PLUGIN_DIR SOURCE_DIR
set -u
case_name=$1 bin=$2 runner=$3 plugins=$4 src=$5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect CODE TEXT COMMAND...: exit code CODE and TEXT in the output.
expect() {
  local code=$1 text=$2
  shift 2
  timeout 120 "$@" > "$work/out" 2>&1
  local rc=$?
  [ $rc -eq "$code" ] || { cat "$work/out"; fail "$*: expected exit $code, got $rc"; }
  grep -qF -- "$text" "$work/out" || { cat "$work/out"; fail "$*: expected '$text'"; }
}

case "$case_name" in
  conformance_args)
    good=$plugins/libtest_good.so
    expect 2 "unknown argument '--libary'" "$runner" --libary "$good"
    expect 2 "--library needs a path" "$runner" --library
    expect 2 "--library needs a path" "$runner" --library --gtest_brief=1
    expect 2 "unknown argument '$good'" "$runner" "$good"
    expect 2 "the filter selected no test" "$runner" --library "$good" --gtest_filter='Nonexistent*'
    expect 2 "sampler plugin 'rrt' of $(realpath "$plugins/libtest_builtin_clash.so") is also registered by" \
      "$runner" --library "$plugins/libtest_builtin_clash.so"
    expect 2 "cannot load /nonexistent/libx.so" "$runner" --library=/nonexistent/libx.so
    expect 0 "SamplerConformance/test_sampler." "$runner" --library "$good" --gtest_list_tests
    expect 2 "--timeout-s needs a number of seconds" "$runner" --timeout-s 0 --library "$good"
    # A method that never returns fails the run by name instead of hanging it.
    expect 1 "SamplerConformance/test_hanging_sampler.NodesStayInRegionAndFree still running after 2 s" \
      "$runner" --timeout-s 2 --library "$plugins/libtest_throwing_sampler.so" \
      --gtest_filter='SamplerConformance/test_hanging_sampler.NodesStayInRegionAndFree'
    ;;
  run_failure)
    for entry in "test_throwing_sampler|plan() threw: probe grow failure" \
                 "test_int_throwing_sampler|plan() threw an exception that is not a std::exception" \
                 "test_rootless_sampler|plan() threw: sampler 'test_rootless_sampler' returned a tree that breaks the Sampler contract: status ok without nodes" \
                 "test_rootless_timeout_sampler|plan() threw: sampler 'test_rootless_timeout_sampler' returned a tree that breaks the Sampler contract: status timeout without nodes"; do
      sampler=${entry%%|*} message=${entry#*|}
      cat > "$work/c.yaml" <<YAML
plugin_paths: [$plugins/libtest_throwing_sampler.so]
scene: {mesh: builtin:quick}
run: {max_time_s: 60}
planner: {type: rh_nbv, sampler: {type: $sampler}}
YAML
      expect 3 "plugin failure: planner 'rh_nbv': $message" "$bin" run "$work/c.yaml" --out "$work/out_$sampler" --no-progress
      [ ! -e "$work/out_$sampler" ] || fail "$sampler: a failed run wrote $work/out_$sampler"
    done
    # validate constructs the nested plugins too.
    sed -i 's/type: test_rootless_timeout_sampler/type: test_constructor_throwing_sampler/' "$work/c.yaml"
    expect 3 "plugin failure: planner.sampler 'test_constructor_throwing_sampler': construction threw: probe constructor failure" \
      "$bin" validate "$work/c.yaml"
    sed -i 's/type: test_constructor_throwing_sampler/type: test_undeclared_reading_sampler/' "$work/c.yaml"
    expect 3 "plugin failure: planner.sampler: the code reads parameter 'stepm', which is not declared" \
      "$bin" validate "$work/c.yaml"
    ;;
  plugin_path)
    # A library on SURFSCOUT_PLUGIN_PATH that does not load would leave the
    # config with another plugin of the name it asks for: an error, not a warning.
    config=$src/configs/quick_sbe.yaml
    SURFSCOUT_PLUGIN_PATH=$plugins expect 2 "libtest_abi_mismatch.so: ABI version" "$bin" validate "$config"
    SURFSCOUT_PLUGIN_PATH=$plugins expect 2 "libtest_builtin_clash.so: registration failed: duplicate sampler plugin 'rrt'" \
      "$bin" run "$config" --out "$work/run"
    [ ! -e "$work/run" ] || fail "a run started with a broken plugin path"
    # The listing still shows what loaded.
    SURFSCOUT_PLUGIN_PATH=$plugins expect 2 "depth_camera" "$bin" plugins
    mkdir -p "$work/empty" "$work/noprefix"
    SURFSCOUT_PLUGIN_PATH=$work/empty expect 2 "empty: no plugin library (lib*.so) in this folder" \
      "$bin" validate "$config"
    cp "$plugins/libtest_good.so" "$work/noprefix/myplugin.so"
    SURFSCOUT_PLUGIN_PATH=$work/noprefix expect 2 "not loaded, as the name does not match: myplugin.so" \
      "$bin" validate "$config"
    expect 0 "OK" "$bin" validate "$config"
    # A plugin printing while it registers does not corrupt the JSON on stdout.
    mkdir -p "$work/printing"
    cp "$plugins/libtest_printing_register.so" "$work/printing/"
    SURFSCOUT_PLUGIN_PATH=$work/printing "$bin" plugins --json > "$work/p.json" 2> "$work/p.err" \
      || fail "plugins --json with a printing plugin exited non-zero"
    python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert any(p["name"] == "test_printing_sampler" for p in d["interfaces"]["sampler"])' "$work/p.json" \
      || { head -c 300 "$work/p.json"; fail "plugins --json is not JSON listing the printing plugin"; }
    grep -q "printf while registering" "$work/p.err" || fail "the plugin's output is lost"
    grep -q "std::cout while registering" "$work/p.err" || fail "the plugin's std::cout output is lost"
    ;;
  no_plugins)
    # A config's plugin_paths runs the library's code when loaded: validate
    # runs it; validate --no-plugins loads nothing and checks the rest.
    cat > "$work/c.yaml" <<YAML
plugin_paths: [$plugins/libtest_printing_register.so]
scene: {mesh: builtin:quick}
planner: {type: rh_nbv, sampler: {type: test_printing_sampler}}
YAML
    "$bin" validate "$work/c.yaml" > "$work/out" 2>&1
    grep -q "printf while registering" "$work/out" || { cat "$work/out"; fail "validate did not load the library"; }
    SURFSCOUT_PLUGIN_PATH="$plugins" "$bin" validate --no-plugins "$work/c.yaml" > "$work/out" 2>&1 \
      || { cat "$work/out"; fail "validate --no-plugins failed"; }
    cat "$work/out"
    if grep -q "while registering" "$work/out"; then fail "--no-plugins ran the library's code"; fi
    grep -q "OK without loading plugins" "$work/out" || fail "no OK line"
    grep -q "planner 'rh_nbv' (planner)" "$work/out" || fail "the unchecked planner is not named"
    expect 2 "scene.start = [1, 2, 3]: needs 4 values" \
      "$bin" validate --no-plugins "$work/c.yaml" --set 'scene.start=[1,2,3]'
    expect 2 "run.max_time_s = -1: out of range" \
      "$bin" validate --no-plugins "$work/c.yaml" --set run.max_time_s=-1
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "plugin_faults.$case_name: ok"
