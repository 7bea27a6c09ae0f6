# SBE (Song & Jo 2018) on the small built-in test scene: a few simulated
# minutes. The box is two-thirds explored after the first frames, so the
# paper's 90 % rule would stop the run before the surfaces are inspected: the
# demo runs SBE to its own done rule instead, and samples the coverage curve
# every 30 s so that the report's curves show the run.
seed: 1
scene:
  mesh: builtin:quick
run:
  max_time_s: 1800
  stop_explored_fraction: 1.0
  coverage_curve_interval_s: 30
planner:
  type: sbe
  sampler:
    type: rrt
