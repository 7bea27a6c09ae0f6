# Many runs: sweeps, their summaries, Slurm scripts, reports.
surfscout_add_subsystem(experiments PUBLIC surfscout_sim
  PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog)
