#pragma once
// The triangle soups a scene is built from (scene.cpp): a mesh file read with
// assimp, or a Gazebo world or model (gazebo_scene.cpp) as the geometry of
// its visuals. Coordinates in metres, before the `scene:` pose keys apply.

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "surfscout/sdk/types.hpp"

namespace surfscout {

/// A triangle soup in double precision, before cleanup.
struct RawMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;

  /// Adds `other`'s triangles, each vertex scaled per axis then transformed.
  void append(const RawMesh& other, const Eigen::Isometry3d& X, const Vec3& scale);
};

/// The triangles of a mesh file (COLLADA <unit> honoured), or a SceneError
/// that starts with `where`.
RawMesh readMeshFile(const std::filesystem::path& file, const std::string& where);

/// Whether `path` names a Gazebo scene: an SDFormat file (.world, .sdf) or a
/// model folder (one holding model.sdf).
bool isGazeboScene(const std::filesystem::path& path);

/// Every visual of every model of a Gazebo world (or of one model) in the
/// world frame: meshes (their <scale> applied), boxes, cylinders and spheres.
/// model:// URIs are looked up in the scene file's folder, its parent and
/// the folders of GAZEBO_MODEL_PATH. Throws SceneError starting with `where`
/// and naming the model, link and visual at fault.
RawMesh readGazeboScene(const std::filesystem::path& path, const std::string& where);

}  // namespace surfscout
