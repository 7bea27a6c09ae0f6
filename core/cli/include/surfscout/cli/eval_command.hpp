#pragma once
// `surfscout eval`: surface coverage and confidence of a reconstruction (a PLY
// of surface points) against a scene's mesh, as JSON on stdout
// (docs/evaluation.md).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace surfscout {

struct EvalOptions {
  std::string mesh;              // "builtin:NAME" or a mesh file
  double scale = 1.0;            // factor on the mesh data (scene.scale)
  std::vector<double> box;       // {} or xmin ymin zmin xmax ymax zmax, metres in W
  std::vector<double> start;     // {} or x y z: seed of the free-space flood fill
  std::filesystem::path points;  // the reconstruction, PLY
  double threshold_m = 0.05;     // observed-point distance
  double spacing_m = 0.01;       // ground-truth sampling lattice
  double min_passage_m = 0.9;    // computeFreeSpace's passage rule, as in a run
};

/// Declares the `eval` subcommand and its flags on `app`, bound to `options`
/// (which must outlive parsing).
CLI::App* addEvalSubcommand(CLI::App& app, EvalOptions& options);

/// Runs the evaluation and prints one JSON object to `out`. Returns 0, or 2
/// after printing to `err` a message naming the flag or file and the rule that
/// was broken (bad numbers, missing or unreadable mesh or PLY).
int runEvalCommand(const EvalOptions& options, std::ostream& out = std::cout,
                   std::ostream& err = std::cerr);

}  // namespace surfscout
