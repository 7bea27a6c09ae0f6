# Online-INSP (Song & Jo 2017) on the Gazebo powerplant mesh (Scenario 2 of the paper). The model is
# 99 x 65 x 48 m natively; at scale 0.5 its footprint spans x -26.3..23.3,
# y -14.6..17.8 m, and the paper's 50 x 32 x 12 m box is that footprint from
# 0 to 12 m. The box's y range starts at -16 rather than at the footprint's
# -14.6: the main building's front wall stands at y = -14.25, and a box edge
# closer than the robot's size would hide it from every pose (docs/evaluation.md).
# The 1.8 m strip beyond y = 16 falls outside the box. Override the mesh path
# with --set scene.mesh=PATH.
seed: 1
scene:
  mesh: ../../shared/scenes/powerplant/powerplant.dae
  scale: 0.5
  box_min_m: [-26.5, -16.0, 0]
  box_max_m: [23.5, 16.0, 12]
  start: [-24.5, -12.4, 2.0, 0.0]
run:
  max_time_s: 14400
planner:
  type: online_insp
  sampler:
    type: rrt
