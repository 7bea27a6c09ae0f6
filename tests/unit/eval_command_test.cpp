#include "surfscout/cli/eval_command.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "surfscout/eval/evaluation.hpp"
#include "surfscout/sdk/ply.hpp"
#include "surfscout/sim/scene.hpp"

namespace surfscout {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("surfscout_eval_command_test_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  std::filesystem::path file(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct Outcome {
  int code;
  std::string out;
  std::string err;
};

Outcome run(const EvalOptions& options) {
  std::ostringstream out, err;
  const int code = runEvalCommand(options, out, err);
  return {code, out.str(), err.str()};
}

// The quick scene's own surface sampled at 3 cm, as a PLY.
std::filesystem::path writeQuickSample(const TempDir& dir, double confidence) {
  ParamSet params;
  params.owner = "scene";
  const ParamSpecs specs = sceneParamSpecs();
  for (const ParamSpec& spec : specs.specs()) params.values[spec.name] = *spec.default_value;
  const Scene scene = buildScene(params);
  std::vector<SurfacePoint> points;
  for (const Eigen::Vector3f& p : sampleSurface(scene.mesh_W, scene.box_W, 0.03).points_W) {
    points.push_back({p.cast<double>(), Vec3::UnitZ(), confidence});
  }
  const std::filesystem::path file = dir.file("quick.ply");
  writeSurfacePly(file, points);
  return file;
}

EvalOptions quickOptions(const std::filesystem::path& points) {
  EvalOptions options;
  options.mesh = "builtin:quick";
  options.points = points;
  options.spacing_m = 0.02;
  return options;
}

TEST(EvalCommand, PrintsTheMetricsOfAReconstructionAsJson) {
  const TempDir dir;
  const Outcome outcome = run(quickOptions(writeQuickSample(dir, 0.75)));
  ASSERT_EQ(outcome.code, 0) << outcome.err;
  EXPECT_EQ(outcome.err, "");
  const nlohmann::json result = nlohmann::json::parse(outcome.out);
  EXPECT_GE(result["surface_coverage"].get<double>(), 0.999);
  EXPECT_GE(result["observable_coverage"].get<double>(), 0.999);
  // Every face of the builtin scenes has free space in front of it.
  EXPECT_GT(result["observable_share"].get<double>(), 0.99);
  EXPECT_DOUBLE_EQ(result["avg_confidence"].get<double>(), 0.75);
  const auto histogram = result["confidence_histogram"].get<std::vector<std::size_t>>();
  ASSERT_EQ(histogram.size(), 10u);
  EXPECT_EQ(histogram[7], result["reconstructed_points"].get<std::size_t>());
  EXPECT_EQ(result["reconstructed_points"], result["input_points"]);
  EXPECT_GT(result["gt_points"].get<std::size_t>(), 60.0 / (0.02 * 0.02));
  EXPECT_NEAR(result["gt_area_m2"].get<double>(), 60.87, 0.01);
  EXPECT_EQ(result["threshold_m"].get<double>(), 0.05);
  EXPECT_EQ(result["spacing_m"].get<double>(), 0.02);
  EXPECT_EQ(result["box_m"], nlohmann::json::parse("[-6, -6, 0, 6, 6, 5]"));
  EXPECT_EQ(result["flood_seed_m"], nlohmann::json::parse("[-4.5, -4.5, 1.5]"));
}

TEST(EvalCommand, AMeshFileGetsItsBoundsAsTheBoxAndFindsAFloodSeed) {
  const TempDir dir;
  const std::filesystem::path mesh = dir.file("cube.obj");
  std::ofstream(mesh) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
                         "f 1 4 3\nf 1 3 2\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\n"
                         "f 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  const std::filesystem::path points = dir.file("empty.ply");
  writeSurfacePly(points, {});
  EvalOptions options;
  options.mesh = mesh.string();
  options.scale = 2.0;
  options.points = points;
  options.spacing_m = 0.05;
  const Outcome outcome = run(options);
  ASSERT_EQ(outcome.code, 0) << outcome.err;
  const nlohmann::json result = nlohmann::json::parse(outcome.out);
  // Bounds (0, 0, 0)..(2, 2, 2) grown by 1 m sideways and upwards.
  EXPECT_EQ(result["box_m"], nlohmann::json::parse("[-1, -1, 0, 3, 3, 3]"));
  EXPECT_EQ(result["surface_coverage"].get<double>(), 0.0);
  EXPECT_TRUE(result["avg_confidence"].is_null());
  EXPECT_NEAR(result["gt_area_m2"].get<double>(), 24.0, 1e-3);
  EXPECT_NEAR(result["observable_share"].get<double>(), 5.0 / 6.0, 0.005);  // not the bottom
}

TEST(EvalCommand, BadInputNamesTheFlagAndTheRule) {
  const TempDir dir;
  const std::filesystem::path points = writeQuickSample(dir, 1.0);
  const auto fails = [&](const EvalOptions& options) {
    const Outcome outcome = run(options);
    EXPECT_EQ(outcome.code, 2);
    EXPECT_EQ(outcome.out, "");
    return outcome.err;
  };
  EvalOptions options = quickOptions(dir.file("missing.ply"));
  EXPECT_THAT(fails(options), AllOf(HasSubstr("--points"), HasSubstr("missing.ply")));

  options = quickOptions(points);
  options.threshold_m = -0.05;
  EXPECT_THAT(fails(options), AllOf(HasSubstr("--threshold = -0.05"), HasSubstr("positive")));

  options = quickOptions(points);
  options.spacing_m = 0.1;
  EXPECT_THAT(fails(options),
              AllOf(HasSubstr("--spacing = 0.1"), HasSubstr("at most --threshold")));

  options = quickOptions(points);
  options.scale = 0;
  EXPECT_THAT(fails(options), HasSubstr("--scale = 0"));

  options = quickOptions(points);
  options.box = {1, 2, 3};
  EXPECT_THAT(fails(options), HasSubstr("--box: needs 6 values"));

  options = quickOptions(points);
  options.box = {0, 0, 0, 1, -1, 1};
  EXPECT_THAT(fails(options), HasSubstr("--box: max -1 must exceed min 0 on axis y"));

  options = quickOptions(points);
  options.box = {20, 20, 0, 21, 21, 1};
  EXPECT_THAT(fails(options), AllOf(HasSubstr("--box"), HasSubstr("no part of the mesh")));

  options = quickOptions(points);
  options.start = {100, 0, 1};
  EXPECT_THAT(fails(options),
              AllOf(HasSubstr("--start (100, 0, 1)"), HasSubstr("outside the box")));

  options = quickOptions(points);
  options.start = {2, 0, 1.5};  // inside the quick scene's block
  EXPECT_THAT(fails(options), AllOf(HasSubstr("--start"), HasSubstr("inside the structure")));

  options = quickOptions(points);
  options.mesh = dir.file("nowhere.obj").string();
  EXPECT_THAT(fails(options),
              AllOf(HasSubstr("--mesh"), HasSubstr("nowhere.obj"), HasSubstr("does not exist")));

  const std::filesystem::path garbage = dir.file("garbage.ply");
  std::ofstream(garbage) << "not a ply\n";
  options = quickOptions(garbage);
  EXPECT_THAT(fails(options), AllOf(HasSubstr("--points"), HasSubstr("garbage.ply")));
}

}  // namespace
}  // namespace surfscout
