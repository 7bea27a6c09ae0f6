# A small sweep on the built-in quick scene: the four planners, 3 seeds each.
# A few minutes on 2 cores:
#   surfscout sweep configs/sweeps/quick.yaml --jobs 2
# A planner is one more line under `planners`.
name: quick
config: ../{scene}_{planner}.yaml
scenes: [quick]
planners:
  - {name: sbe, label: SBE}
  - {name: online_insp, label: Online-INSP}
  - {name: rh_nbv, label: RH-NBV}
  - {name: pattern, label: pattern}
seeds: {from: 1, to: 3}
# The box is two-thirds explored after the first frames, so the 90 % rule says
# little here: every planner runs to its own done rule, as the demo does.
set:
  run.stop_explored_fraction: 1.0
