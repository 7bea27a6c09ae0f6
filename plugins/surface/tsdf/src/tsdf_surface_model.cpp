// SurfaceModel "tsdf": a hashed-block TSDF (tsdf_volume.hpp) behind the
// plugin interface. Choices and defaults are explained in docs/surface-model.md.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/interfaces/surface_model.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/memory_budget.hpp"
#include "surfscout/sdk/plugin_api.hpp"
#include "surfscout/sdk/ply.hpp"
#include "tsdf_volume.hpp"

namespace surfscout::tsdf {
namespace {

ParamSpecs tsdfSpecs() {
  ParamSpecs specs;
  specs.real("voxel_size_m", 0.03125, 0.001, 1.0, "m", "edge length of a voxel (Table I)")
      .real("truncation_m", 0.125, 0.002, 10.0, "m",
            "depth of the band in front of each measured surface that a frame updates (and "
            "the clamp of positive distances); at least 2 voxels")
      .real("truncation_behind_m", 0.0625, 0.001, 10.0, "m",
            "depth of the band behind each measured surface that a frame updates; between 1 "
            "voxel and truncation_m")
      .real("max_weight", 10.0, 1.0, 1e6, "",
            "weight cap w_max: observations that make a surface point fully confident "
            "(confidence = weight / max_weight)")
      .real("max_integration_range_m", 8.0, 0.01, 1000.0, "m",
            "pixels with a larger depth are ignored")
      .integer("threads", 2, 1, 64, "", "worker threads for integration and extraction")
      .boolean("save_mesh", false,
               "save() also writes <stem>_mesh.ply, the zero level set as a triangle mesh "
               "coloured by confidence (red 0 .. green 1)");
  return specs;
}

TsdfConfig configFrom(const ParamSet& params) {
  TsdfConfig config;
  config.voxel_size_m = params.getDouble("voxel_size_m");
  config.truncation_m = params.getDouble("truncation_m");
  config.truncation_behind_m = params.getDouble("truncation_behind_m");
  config.max_weight = params.getDouble("max_weight");
  config.max_integration_range_m = params.getDouble("max_integration_range_m");
  config.threads = static_cast<int>(params.getInt("threads"));
  if (config.truncation_m < 2 * config.voxel_size_m) {
    std::ostringstream out;
    out << params.owner << ".truncation_m = " << config.truncation_m
        << ": must be at least 2 x voxel_size_m (" << 2 * config.voxel_size_m
        << "), otherwise the voxels on both sides of an obliquely seen surface can fall "
           "outside the band and its zero crossings are lost";
    throw ParamError(out.str());
  }
  if (config.truncation_behind_m < config.voxel_size_m ||
      config.truncation_behind_m > config.truncation_m) {
    std::ostringstream out;
    out << params.owner << ".truncation_behind_m = " << config.truncation_behind_m
        << ": must lie in [voxel_size_m, truncation_m] = [" << config.voxel_size_m << ", "
        << config.truncation_m
        << "]: below one voxel the voxel behind a surface is missed and no zero crossing forms";
    throw ParamError(out.str());
  }
  return config;
}

/// Red (confidence 0) through yellow (0.5) to green (1).
Rgb confidenceColor(double confidence) {
  const double c = std::clamp(confidence, 0.0, 1.0);
  const auto channel = [](double x) { return static_cast<std::uint8_t>(std::lround(255 * x)); };
  return Rgb{channel(std::min(1.0, 2 * (1 - c))), channel(std::min(1.0, 2 * c)), 0};
}

/// Not thread safe for integrate()/reset(); extract() and save() may run
/// concurrently with each other (they only read the volume).
class TsdfSurfaceModel final : public SurfaceModel {
 public:
  explicit TsdfSurfaceModel(const ParamSet& params)
      : config_(configFrom(params)),
        save_mesh_(params.getBool("save_mesh")),
        owner_(params.owner) {}

  void setup(const Aabb& box_W) override {
    lifecycle_.requireNotSetUp("setup");
    requireBandWithinBudget(box_W);
    volume_.emplace(config_, box_W);
    lifecycle_.markSetUp();
  }

  double resolution() const override { return config_.voxel_size_m; }

  void integrate(const DepthImage& frame) override {
    lifecycle_.requireSetUp("integrate");
    volume_->integrate(frame);
  }

  std::vector<SurfacePoint> extract(const Aabb& region_W) const override {
    lifecycle_.requireSetUp("extract");
    return volume_->extract(region_W);
  }

  double surfaceAreaM2() const override {
    lifecycle_.requireSetUp("surfaceAreaM2");
    return volume_->surfaceAreaM2();
  }

  void save(const std::filesystem::path& file) const override {
    lifecycle_.requireSetUp("save");
    writeSurfacePly(file, volume_->extract(volume_->box()));
    if (!save_mesh_) return;
    std::vector<double> confidences;
    const TriangleMesh mesh = volume_->mesh(volume_->box(), confidences);
    std::vector<Rgb> colors(confidences.size());
    std::transform(confidences.begin(), confidences.end(), colors.begin(), confidenceColor);
    writeMeshPly(file.parent_path() / (file.stem().string() + "_mesh.ply"), mesh, colors);
  }

  void reset() override {
    lifecycle_.requireSetUp("reset");
    volume_->clear();
  }

 private:
  Lifecycle lifecycle_{"TsdfSurfaceModel"};
  TsdfConfig config_;
  bool save_mesh_;
  std::string owner_;  // the config path of this model ("surface"), for messages
  /// Blocks are allocated along the band around what the camera sees, not
  /// for the box; the surface the band follows is estimated by the area of
  /// the box's six faces (a structure filling its box has about that much),
  /// and partial blocks by half as much again.
  void requireBandWithinBudget(const Aabb& box_W) const {
    constexpr double kPartialBlocks = 1.5;
    const Vec3 size = box_W.size();
    const double area_m2 = 2 * (size.x() * size.y() + size.y() * size.z() + size.z() * size.x());
    const double band_m = config_.truncation_m + config_.truncation_behind_m;
    const double voxels = area_m2 * band_m / std::pow(config_.voxel_size_m, 3);
    requireWithinMemoryBudget(kPartialBlocks * sizeof(Voxel) * voxels,
                              owner_ + ".voxel_size_m = " + formatNumber(config_.voxel_size_m),
                              "a band of " + formatNumber(band_m) + " m (" + owner_ +
                                  ".truncation_m + truncation_behind_m) along " +
                                  formatNumber(area_m2) + " m^2 of surface, the box's faces",
                              "use larger voxels or a thinner band, or set a larger budget");
  }

  std::optional<TsdfVolume> volume_;  // built by setup(), which knows the box
};

}  // namespace
}  // namespace surfscout::tsdf

SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::SurfaceModel>(
      "tsdf",
      "truncated signed distance field on hashed 8^3-voxel blocks, projective integration with "
      "weight 1 per frame capped at max_weight; surface points are the zero crossings, "
      "confidence = weight / max_weight",
      surfscout::tsdf::tsdfSpecs(), [](const surfscout::ParamSet& params) {
        return std::make_unique<surfscout::tsdf::TsdfSurfaceModel>(params);
      });
}
