# RH-NBV on the small built-in test scene: a few simulated minutes.
seed: 1
scene:
  mesh: builtin:quick
run:
  max_time_s: 1800
planner:
  type: rh_nbv
  sampler:
    type: rrt
