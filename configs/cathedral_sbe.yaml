# SBE (Song & Jo 2018) on the built-in `cathedral` scene (one complex structure,
# 22 x 46 x 25 m box), mirroring the paper's Scenario 1.
seed: 1
scene:
  mesh: builtin:cathedral
run:
  max_time_s: 10800
planner:
  type: sbe
  sampler:
    type: rrt
