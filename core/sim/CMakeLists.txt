# The simulated world and the run: scenes, the robot's URDF, the collision
# audit and the mission.
surfscout_add_subsystem(sim PUBLIC surfscout_host surfscout_eval
  PRIVATE nlohmann_json::nlohmann_json spdlog::spdlog assimp::assimp fcl urdfdom::urdfdom_model
          sdformat12::sdformat12)
add_dependencies(surfscout_sim surfscout_git_revision)
target_include_directories(surfscout_sim PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(surfscout_sim PRIVATE SURFSCOUT_VERSION="${PROJECT_VERSION}")
