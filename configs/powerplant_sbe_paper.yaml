# SBE as the paper describes it (Song & Jo 2018, Algorithms 1-2, Table I), on
# the powerplant scene of configs/powerplant_sbe.yaml: every deviation of the
# shipped `sbe` defaults switched off, so that the two can be compared on the
# same seeds (docs/planners.md lists each deviation and what it was measured
# to do). Override the mesh path with --set scene.mesh=PATH.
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
  type: sbe
  sampler:
    type: rrt
  # IV.D: θ_front counts new frontier points; the flight between views keeps its yaw.
  front_threshold_counts: points
  plan_headings: false
  # IV.D 2: the cover region from the sensor's min range, the detour bound alone.
  min_view_distance_m: 0.0
  min_detour_allowance_m: 0.0
  # IV.B, Eq. 1: unknown volume only, tree nodes only, one threshold.
  surface_gain_m3_per_point: 0.0
  surface_goal_clusters: 0
  global_min_gain_m3: 0.5
  relocation_candidates: 0
  # IV.A: the shortest sector tour, every passed sector visited.
  structure_first: false
  visit_passed_sectors: true
  layer_by_layer: false
  # IV.C: P_surf as the analysis gives it.
  drop_free_tentative_points: false
