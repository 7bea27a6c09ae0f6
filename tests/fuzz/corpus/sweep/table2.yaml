# The paper's Table II (Song & Jo, ICRA 2018, Section V): both scenarios, the
# three planners, 10 seeded runs each; the summary prints the paper's means
# beside ours. Hours of CPU: run it with --jobs N on a large machine or queue
# it on a cluster with --emit slurm (docs/experiments.md).
#   surfscout sweep configs/sweeps/table2.yaml --jobs 8 --out results/table2
name: table2
config: ../{scene}_{planner}.yaml
scenes:
  - {name: collapsed_industrial, label: "Scenario 1*"}
  - {name: powerplant, label: "Scenario 2"}
planners:
  - {name: rh_nbv, label: RH-NBV}
  - {name: online_insp, label: Online-INSP}
  - {name: sbe, label: SBE}
seeds: {from: 1, to: 10}
paper:
  source: "Song & Jo, ICRA 2018, Table II, means of 10 runs"
  values:
    collapsed_industrial:
      rh_nbv: {completion_time_min: 62.92, path_length_m: 583, coverage_pct: 87.75, avg_confidence: 0.77}
      online_insp: {completion_time_min: 55.28, path_length_m: 506, coverage_pct: 93.36, avg_confidence: 0.80}
      sbe: {completion_time_min: 57.88, path_length_m: 521, coverage_pct: 97.50, avg_confidence: 0.84}
    powerplant:
      rh_nbv: {completion_time_min: 41.26, path_length_m: 376, coverage_pct: 85.59, avg_confidence: 0.80}
      online_insp: {completion_time_min: 30.56, path_length_m: 286, coverage_pct: 90.45, avg_confidence: 0.85}
      sbe: {completion_time_min: 34.67, path_length_m: 324, coverage_pct: 96.32, avg_confidence: 0.88}
notes:
  - "* Scenario 1 is a stand-in: the paper flew around a Notre Dame model (box 22 x 46 x 25 m),
    which is not available, so these runs use the Gazebo collapsed_industrial mesh, another
    single complex structure. The paper's Scenario 1 figures in parentheses are for Notre Dame:
    compare the planners' ordering, not the absolute values."
  - "Scenario 2 is the Gazebo powerplant at scale 0.5 in the paper's 50 x 32 x 12 m box
    (configs/powerplant_*.yaml)."
