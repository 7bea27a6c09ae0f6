# Collision safety at scale (docs/reliability.md): every planner on every
# built-in scene and both shared meshes, 5 seeds each, 100 runs; the summary's
# collision total must be 0. The first 10 simulated minutes of each run, where
# planners fly closest to what they have not yet mapped. About 1.5 h on one
# core; needs ../shared/scenes for powerplant and collapsed_industrial:
#   surfscout sweep configs/sweeps/collision_safety.yaml --jobs 1
name: collision_safety
config: ../{scene}_{planner}.yaml
scenes: [quick, plant, cathedral, powerplant, collapsed_industrial]
planners: [sbe, online_insp, rh_nbv, pattern]
seeds: {from: 1, to: 5}
set:
  run.max_time_s: 600
  run.save_octomap: false
  run.analyze_at_end: false
