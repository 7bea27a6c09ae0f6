// Gazebo worlds and model folders as `scene.mesh` (core/sim/src/gazebo_scene.cpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "scene_fixtures.hpp"
#include "surfscout/sim/scene.hpp"

namespace surfscout {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

std::map<std::string, ParamValue> around(const std::string& file) {
  return {{"mesh", file},
          {"box_min_m", std::vector<double>{-6, -6, 0}},
          {"box_max_m", std::vector<double>{6, 6, 5}},
          {"start", std::vector<double>{-5, -5, 1, 0}}};
}

/// A model folder `name` (model.config, model.sdf) whose one visual is a mesh file (relative URI),
/// scaled by `scale` on every axis.
void writeMeshModel(const TempDir& dir, const std::string& name, double scale) {
  dir.write(name + "/meshes/cube.obj", objText(kCubeVertices, kCubeTriangles));
  dir.write(name + "/model.config", "<?xml version='1.0'?>\n<model><name>" + name +
                                        "</name><sdf version='1.6'>model.sdf"
                                        "</sdf></model>\n");
  dir.write(name + "/model.sdf",
            "<?xml version='1.0'?>\n<sdf version='1.6'><model name='" + name +
                "'><static>true</static><link name='body'><visual name='shell'><geometry><mesh>"
                "<uri>meshes/cube.obj</uri><scale>" +
                std::to_string(scale) + " " + std::to_string(scale) + " " + std::to_string(scale) +
                "</scale></mesh></geometry></visual></link></model></sdf>\n");
}

std::string world(const std::string& models) {
  return "<?xml version='1.0'?>\n<sdf version='1.6'><world name='w'>" + models + "</world></sdf>\n";
}

std::string visualModel(const std::string& name, const std::string& pose,
                        const std::string& geometry) {
  return "<model name='" + name + "'><static>true</static><pose>" + pose +
         "</pose><link name='l'><visual name='v'><geometry>" + geometry +
         "</geometry></visual></link></model>";
}

TEST(GazeboScene, AWorldPlacesTheVisualsOfEveryModel) {
  const TempDir dir;
  writeMeshModel(dir, "cube", 2.0);
  const std::string file =
      dir.write("site.world",
                world(visualModel("block", "2 0 0.5 0 0 0", "<box><size>1 1 1</size></box>") +
                      visualModel("pillar", "0 3 0.5 0 0 0",
                                  "<cylinder><radius>0.5</radius><length>1</length></cylinder>") +
                      "<include><uri>model://cube</uri><pose>-2 0 0 0 0 " +
                      std::to_string(std::numbers::pi / 2) + "</pose></include>"));
  const Scene scene = buildScene(sceneParams(around(file)));
  EXPECT_EQ(scene.name, "site");
  // The box 6 m², the scaled cube 24 m², the cylinder 2πrl + 2πr² less its chords.
  const double cylinder_m2 = std::numbers::pi * (1.0 + 0.5);
  EXPECT_NEAR(scene.mesh_W.area(), 30.0 + cylinder_m2, 0.01 * cylinder_m2);
  const Aabb bounds = scene.mesh_W.bounds();
  // The cube [0, 2]^3 turned a quarter about z, then moved to x = -2: x in [-4, -2].
  EXPECT_NEAR(bounds.min.x(), -4.0, 1e-5);
  EXPECT_NEAR(bounds.max.x(), 2.5, 1e-5);
  EXPECT_NEAR(bounds.max.y(), 3.5, 1e-5);
  EXPECT_NEAR(bounds.max.z(), 2.0, 1e-5);
}

TEST(GazeboScene, AModelFolderOrItsFileIsAScene) {
  const TempDir dir;
  writeMeshModel(dir, "cube", 2.0);
  for (const std::filesystem::path& mesh : {dir.path() / "cube", dir.path() / "cube/model.sdf"}) {
    const Scene scene = buildScene(sceneParams(around(mesh.string())));
    EXPECT_NEAR(scene.mesh_W.area(), 24.0, 1e-9) << mesh;
  }
  EXPECT_EQ(buildScene(sceneParams(around((dir.path() / "cube").string()))).name, "cube");
}

TEST(GazeboScene, ErrorsNameTheVisualAndTheRule) {
  const TempDir dir;
  const auto error = [&](const std::string& name, const std::string& models) {
    return sceneError(sceneParams(around(dir.write(name, world(models)))));
  };
  EXPECT_THAT(
      error("missing.world", visualModel("m", "0 0 0 0 0 0",
                                         "<mesh><uri>model://nowhere/meshes/x.dae</uri></mesh>")),
      AllOf(HasSubstr("scene.mesh = '"), HasSubstr("model 'm', link 'l', visual 'v'"),
            HasSubstr("'model://nowhere/meshes/x.dae' not found (looked in")));
  EXPECT_THAT(
      error("plane.world", visualModel("ground", "0 0 0 0 0 0",
                                       "<plane><normal>0 0 1</normal><size>9 9</size></plane>")),
      AllOf(HasSubstr("model 'ground'"),
            HasSubstr("only mesh, box, cylinder and sphere geometry")));
  EXPECT_THAT(error("scheme.world",
                    visualModel("m", "0 0 0 0 0 0", "<mesh><uri>package://p/x.dae</uri></mesh>")),
              HasSubstr("only model://, file:// and relative paths are read"));
  EXPECT_THAT(error("include.world", "<include><uri>model://absent</uri></include>"),
              HasSubstr("cannot read it"));
  EXPECT_THAT(error("empty.world", ""), HasSubstr("no model with a visual geometry"));
  EXPECT_THAT(sceneError(sceneParams(around(dir.write("text.world", "not xml at all\n")))),
              HasSubstr("cannot read it"));
  writeMeshModel(dir, "flat", 0.0);
  EXPECT_THAT(sceneError(sceneParams(around((dir.path() / "flat").string()))),
              HasSubstr("must be positive"));
}

}  // namespace
}  // namespace surfscout
