# The fixed survey (pattern) on the Gazebo powerplant mesh (Scenario 2 of the paper). The model is
# 99 x 65 x 48 m natively; at scale 0.5 its footprint spans x -26.3..23.3,
# y -14.6..17.8 m, and the paper's 50 x 32 x 12 m box is that footprint from
# 0 to 12 m. Override the mesh path with --set scene.mesh=PATH.
seed: 1
scene:
  mesh: ../../shared/scenes/powerplant/powerplant.dae
  scale: 0.5
  box_min_m: [-26.5, -14.4, 0]
  box_max_m: [23.5, 17.6, 12]
  start: [-24.5, -12.4, 2.0, 0.0]
run:
  max_time_s: 7200
planner:
  type: pattern
  sampler:
    type: rrt
