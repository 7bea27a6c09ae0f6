// SurfaceAnalyzer "surface_frontier": the incomplete surface found from the
// surface points directly, without reconstructing a closed surface (issue 19's
// alternative to "poisson"). The points are binned on a grid cell_factor model
// voxels wide, one sample per cell and side; where a sample's neighbours along
// the surface leave a gap wider than min_gap_deg (the surface's frontier, next
// to what no frame has reached), the surface is continued across the gap, flat,
// for up to fill_distance_m. Every sample gets Conf(p) (Eq. 2: the mean
// confidence of the points near p, 0 where there are none); P_surf is Conf <
// low_conf_threshold. What Poisson closes by solving for an indicator function
// over the whole region this closes from the frontier inwards, at a cost that
// grows with the points and not with the region's volume.
//
// Differences from "poisson", by design: a gap wider than twice fill_distance_m
// is continued from its sides but not closed; a surface is continued flat, so
// a curved one drifts off by d^2 / 2R after d metres; and a frontier at a
// convex edge (the end of a wall at a corner) is no gap, since the other
// surface is next to it.

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "surface_cells.hpp"
#include "surfscout/sdk/interfaces/surface_analyzer.hpp"
#include "surfscout/sdk/lifecycle.hpp"
#include "surfscout/sdk/plugin_api.hpp"

namespace surfscout::surface_frontier {
namespace {

ParamSpecs frontierSpecs() {
  ParamSpecs specs;
  specs
      .integer("cell_factor", 8, 2, 256, "",
               "the grid's cells are this many model voxels wide (8 x 0.03125 m = 0.25 m, about "
               "Poisson's sample_spacing_m)")
      .real("min_gap_deg", 100.0, 60.0, 300.0, "deg",
            "a sample whose same-surface neighbours, seen along the surface, leave a wider gap "
            "is on the frontier (a straight edge leaves 180, a grid's interior 45)")
      .real("fill_distance_m", 1.5, 0.0, 100.0, "m",
            "the surface is continued this far beyond its frontier (a hole up to twice this "
            "wide is closed)")
      .real("conf_radius_m", 0.25, 0.001, 100.0, "m",
            "Conf(p) averages the confidence of the points of the cells whose mean lies within "
            "this distance of p")
      .real("low_conf_threshold", 0.4, 0.0, 1.0, "",
            "samples with Conf below this are P_surf (theta_low-conf, Table I)")
      .integer("min_points", 50, 1, 1e9, "",
               "fewer surface points than this inside the region give kTooFewPoints");
  return specs;
}

class SurfaceFrontierAnalyzer final : public SurfaceAnalyzer {
 public:
  explicit SurfaceFrontierAnalyzer(const ParamSet& params)
      : cell_factor_(static_cast<int>(params.getInt("cell_factor"))),
        min_gap_rad_(params.getDouble("min_gap_deg") * std::numbers::pi / 180.0),
        fill_distance_m_(params.getDouble("fill_distance_m")),
        conf_radius_m_(params.getDouble("conf_radius_m")),
        low_conf_threshold_(params.getDouble("low_conf_threshold")),
        min_points_(static_cast<std::size_t>(params.getInt("min_points"))) {}

  void setup() override {
    lifecycle_.requireNotSetUp("setup");
    lifecycle_.markSetUp();
  }

  SurfaceAnalysis analyze(const std::vector<SurfacePoint>& surface_W, const Aabb& region_W,
                          double model_voxel_m) override {
    lifecycle_.requireSetUp("analyze");
    if (auto rejected = rejectAnalysisInputs(surface_W, region_W, model_voxel_m, min_points_))
      return *rejected;
    SurfaceAnalysis result;
    CellOptions options;
    options.cell_m = cell_factor_ * model_voxel_m;
    options.min_gap_rad = min_gap_rad_;
    options.fill_distance_m = fill_distance_m_;
    options.conf_radius_m = conf_radius_m_;
    // Two cells beyond the region: its own sides are no frontier when the
    // surface goes on past them.
    SurfaceCells cells(surface_W, region_W.grown(2 * options.cell_m), options);
    cells.fill(region_W);
    cells.score();
    result.tentative = cells.samples(region_W);
    result.reconstruction_points = cells.observedCount();
    for (const SurfacePoint& sample : result.tentative) {
      if (sample.confidence < low_conf_threshold_) result.low_confidence.push_back(sample);
    }
    result.status = SurfaceAnalysis::Status::kOk;
    result.message = std::to_string(cells.observedCount()) + " observed and " +
                     std::to_string(cells.filledCount()) + " continued cells of " +
                     std::to_string(options.cell_m) + " m";
    return result;
  }

 private:
  const int cell_factor_;
  const double min_gap_rad_;
  const double fill_distance_m_;
  const double conf_radius_m_;
  const double low_conf_threshold_;
  const std::size_t min_points_;
  Lifecycle lifecycle_{"surface_frontier surface analyzer"};
};

}  // namespace
}  // namespace surfscout::surface_frontier

SURFSCOUT_PLUGIN(registry) {
  registry.add<surfscout::SurfaceAnalyzer>(
      "surface_frontier",
      "incomplete surface from the surface points directly: one sample per grid cell and side, "
      "the surface continued flat across the gaps at its frontier for up to fill_distance_m, "
      "Conf = mean confidence of the points near a sample; P_surf = Conf < low_conf_threshold",
      surfscout::surface_frontier::frontierSpecs(), [](const surfscout::ParamSet& params) {
        return std::make_unique<surfscout::surface_frontier::SurfaceFrontierAnalyzer>(params);
      });
}
