# RH-NBV on the small built-in test scene, its trees grown by OMPL's RRT
# (quick_rh_nbv.yaml with the `ompl_rrt` sampler).
seed: 1
scene:
  mesh: builtin:quick
run:
  max_time_s: 1800
planner:
  type: rh_nbv
  sampler:
    type: ompl_rrt
