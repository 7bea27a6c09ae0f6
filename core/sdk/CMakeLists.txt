# Everything a plugin may include or link, and nothing else.
surfscout_add_subsystem(sdk EXPORT PUBLIC Eigen3::Eigen)
