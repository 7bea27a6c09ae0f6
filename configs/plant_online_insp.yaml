# Online-INSP (Song & Jo 2017) on the built-in `plant` scene (several structures, 50 x 32 x 12 m box),
# mirroring the paper's Scenario 2.
seed: 1
scene:
  mesh: builtin:plant
run:
  max_time_s: 14400
planner:
  type: online_insp
  sampler:
    type: rrt
