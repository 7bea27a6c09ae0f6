# Five different mistakes; `surfscout validate` must report all of them.
seed: -3
scene:
  mesh: builtin:quick
  scael: 2
planner:
  type: rh_nbv
  lambda: fast
  sampler:
    type: rtt
run:
  stop_explored_fraction: 1.5
