#pragma once
// What the scene tests share: scene sections with defaults, a temporary
// folder per test, and a unit cube as OBJ text.

#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "surfscout/sim/scene.hpp"

namespace surfscout {

inline ParamSet sceneParams(const std::map<std::string, ParamValue>& overrides) {
  ParamSet params;
  params.owner = "scene";
  const ParamSpecs specs = sceneParamSpecs();
  for (const ParamSpec& spec : specs.specs()) params.values[spec.name] = *spec.default_value;
  for (const auto& [key, value] : overrides) params.values[key] = value;
  return params;
}

inline ParamSet builtin(const std::string& name) {
  return sceneParams({{"mesh", std::string("builtin:") + name}});
}

inline std::string sceneError(const ParamSet& params) {
  try {
    buildScene(params);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no SceneError";
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("surfscout_scene_test_" +
             std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  /// Writes `text` to `name` (a path inside the folder; its folders are made).
  std::string write(const std::string& name, const std::string& text) const {
    std::filesystem::create_directories((path_ / name).parent_path());
    std::ofstream(path_ / name) << text;
    return (path_ / name).string();
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Unit cube [0, 1]^3, 12 outward triangles (OBJ indices are 1-based).
inline const std::vector<std::array<double, 3>> kCubeVertices = {
    {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
inline const std::vector<std::array<int, 3>> kCubeTriangles = {
    {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
    {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};

inline std::string objText(const std::vector<std::array<double, 3>>& vertices,
                           const std::vector<std::array<int, 3>>& triangles) {
  std::ostringstream out;
  for (const auto& v : vertices) out << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto& t : triangles)
    out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return out.str();
}

}  // namespace surfscout
