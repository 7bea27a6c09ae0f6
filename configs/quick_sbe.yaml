# SBE (Song & Jo 2018) on the small built-in test scene: a few simulated minutes.
seed: 1
scene:
  mesh: builtin:quick
run:
  max_time_s: 1800
planner:
  type: sbe
  sampler:
    type: rrt
