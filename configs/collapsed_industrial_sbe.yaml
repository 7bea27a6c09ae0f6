# SBE (Song & Jo 2018) on the Gazebo collapsed_industrial mesh, the stand-in for the
# paper's Scenario 1 (one complex structure; no Notre Dame mesh is available).
# The mesh spans x -10.7..12.4, y -8.9..10.8, z -0.4..24.0 m at scale 1. The box
# follows the margins logic of the builtin cathedral: the footprint grown by 3 m
# on every side, from the ground (z = 0) to 1 m above the top: 29 x 25.7 x 25 m.
# Override the mesh path with --set scene.mesh=PATH.
seed: 1
scene:
  mesh: ../../shared/scenes/collapsed_industrial/collapsed_industrial.dae
  scale: 1.0
  box_min_m: [-13.7, -11.9, 0]
  box_max_m: [15.4, 13.8, 25]
  start: [-12.7, -10.9, 2.0, 0.72]
run:
  max_time_s: 14400
planner:
  type: sbe
