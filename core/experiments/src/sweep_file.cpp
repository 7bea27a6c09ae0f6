#include "surfscout/experiments/sweep_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "surfscout/host/yaml_document.hpp"
#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/memory_budget.hpp"
#include "surfscout/sim/mission.hpp"
#include "sweep_internal.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;

constexpr long long kMaxSeedCount = 100000;  // a range beyond this is a typo

const std::vector<std::string>& knownKeys() {
  static const std::vector<std::string> keys{"name", "config",    "scenes", "planners", "seeds",
                                             "set",  "overrides", "paper",  "notes"};
  return keys;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

/// The node on one line as written: a diagnostic's value, a --set value.
std::string flowText(const YAML::Node& node) {
  if (!node || node.IsNull()) return "";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::optional<long long> integerOf(const YAML::Node& node) {
  long long value = 0;
  if (!node.IsScalar() || !YAML::convert<long long>::decode(node, value)) return std::nullopt;
  return value;
}

std::optional<double> numberOf(const YAML::Node& node) {
  double value = 0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
    return std::nullopt;
  }
  return value;
}

// Names become folder names and table labels: no separators, no hidden files.
bool isPlainName(const std::string& name) {
  if (name.empty() || name.front() == '.') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

const char* const kNameRule = "a name of letters, digits, '_', '-' and '.', not starting with '.'";

std::string setText(const Override& o) { return "--set " + o.path + "=" + o.value; }

/// Validates a sweep file's tree, collecting every problem.
class SweepParser {
 public:
  SweepParser(std::string source, fs::path base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  Sweep parse(const YAML::Node& root) {
    Sweep sweep;
    sweep.base_dir = base_dir_;
    if (!root.IsMap()) {
      report(root, "", flowText(root), "the sweep file must be a map");
      throw ConfigError(diagnostics_);
    }
    for (auto it = root.begin(); it != root.end(); ++it) {
      const std::string key = it->first.Scalar();
      if (std::find(knownKeys().begin(), knownKeys().end(), key) == knownKeys().end()) {
        report(it->first, key, "", "unknown key; known: " + joinNames(knownKeys()));
      }
    }
    if (const auto name = requiredScalar(root, "name")) {
      if (isPlainName(*name)) {
        sweep.name = *name;
      } else {
        report(root["name"], "name", *name, kNameRule);
      }
    }
    sweep.scenes = axis(root, "scenes");
    sweep.planners = axis(root, "planners");
    if (root["seeds"]) {
      sweep.seeds = seeds(root["seeds"]);
    } else {
      report(root, "seeds", "", "required key is missing");
    }
    const std::vector<Override> common = settings(root["set"], "set");
    sweep.variants = variants(root["overrides"]);
    paper(root["paper"], sweep);
    sweep.notes = notes(root["notes"]);
    const auto configs = configFiles(root, sweep);
    if (!diagnostics_.empty()) throw ConfigError(diagnostics_);
    expand(sweep, configs, common);
    sweep.set_origins = std::move(origins_);
    return sweep;
  }

 private:
  void report(const YAML::Node& node, const std::string& path, std::string value,
              std::string rule) {
    Diagnostic d;
    d.source = source_;
    d.path = path;
    d.value = std::move(value);
    d.rule = std::move(rule);
    if (node && node.Mark().line >= 0) {
      d.line = node.Mark().line + 1;
      d.column = node.Mark().column + 1;
    }
    diagnostics_.push_back(std::move(d));
  }

  std::optional<std::string> scalar(const YAML::Node& node, const std::string& path) {
    if (!node.IsScalar() || node.Scalar().empty()) {
      report(node, path, flowText(node), "expected a non-empty text");
      return std::nullopt;
    }
    return node.Scalar();
  }

  std::optional<std::string> requiredScalar(const YAML::Node& map, const std::string& key) {
    const YAML::Node node = map[key];
    if (!node || node.IsNull()) {
      report(map, key, "", "required key is missing");
      return std::nullopt;
    }
    return scalar(node, key);
  }

  /// A list of names, each either `NAME` or `{name: NAME, label: TEXT}`.
  std::vector<SweepAxisEntry> axis(const YAML::Node& root, const std::string& key) {
    std::vector<SweepAxisEntry> entries;
    const YAML::Node node = root[key];
    if (!node || !node.IsSequence() || node.size() == 0) {
      report(node ? node : root, key, flowText(node), "expected a non-empty list of names");
      return entries;
    }
    std::set<std::string> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = key + "[" + std::to_string(i) + "]";
      const YAML::Node item = node[i];
      SweepAxisEntry entry;
      const YAML::Node name_node = item.IsMap() ? item["name"] : item;
      if (item.IsMap()) {
        for (auto it = item.begin(); it != item.end(); ++it) {
          const std::string k = it->first.Scalar();
          if (k != "name" && k != "label") {
            report(it->first, path + "." + k, "", "unknown key; known: name, label");
          }
        }
        if (!name_node) {
          report(item, path + ".name", "", "required key is missing");
          continue;
        }
        if (item["label"]) {
          if (const auto label = scalar(item["label"], path + ".label")) entry.label = *label;
        }
      }
      const auto name = scalar(name_node, path);
      if (!name) continue;
      if (!isPlainName(*name)) {
        report(name_node, path, *name, kNameRule);
        continue;
      }
      if (!seen.insert(*name).second) {
        report(name_node, path, *name, "listed twice");
        continue;
      }
      entry.name = *name;
      if (entry.label.empty()) entry.label = entry.name;
      entries.push_back(std::move(entry));
    }
    return entries;
  }

  std::optional<long long> seed(const YAML::Node& node, const std::string& path) {
    const auto value = integerOf(node);
    if (!value || *value < 0 || *value > kMaxSeed) {
      report(node, path, flowText(node), "expected an integer seed in [0, 2^53]");
      return std::nullopt;
    }
    return value;
  }

  /// A list of integers, or `{from: A, to: B}` (both included).
  std::vector<long long> seeds(const YAML::Node& node) {
    std::vector<long long> out;
    if (node && node.IsMap()) {
      for (auto it = node.begin(); it != node.end(); ++it) {
        const std::string k = it->first.Scalar();
        if (k != "from" && k != "to") {
          report(it->first, "seeds." + k, "", "unknown key; known: from, to");
        }
      }
      if (!node["from"] || !node["to"]) {
        report(node, "seeds", "", "a seed range needs both 'from' and 'to'");
        return out;
      }
      const auto from = seed(node["from"], "seeds.from");
      const auto to = seed(node["to"], "seeds.to");
      if (!from || !to) return out;
      if (*to < *from || *to - *from >= kMaxSeedCount) {
        report(node["to"], "seeds.to", node["to"].Scalar(),
               "must be at least seeds.from and span at most " + std::to_string(kMaxSeedCount) +
                   " seeds");
        return out;
      }
      for (long long s = *from; s <= *to; ++s) out.push_back(s);
      return out;
    }
    if (!node || !node.IsSequence() || node.size() == 0) {
      report(node, "seeds", flowText(node),
             "expected a non-empty list of integers or {from: A, to: B}");
      return out;
    }
    std::set<long long> seen;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string path = "seeds[" + std::to_string(i) + "]";
      const auto s = seed(node[i], path);
      if (!s) continue;
      if (!seen.insert(*s).second) {
        report(node[i], path, node[i].Scalar(), "listed twice");
        continue;
      }
      out.push_back(*s);
    }
    return out;
  }

  /// A map of config keys to values, nested maps flattened to dotted keys, as
  /// `--set key=value` overrides in file order.
  std::vector<Override> settings(const YAML::Node& node, const std::string& path) {
    std::vector<Override> out;
    if (!node) return out;
    if (!node.IsMap() || node.size() == 0) {
      report(node, path, flowText(node), "expected a map of config keys to values");
      return out;
    }
    std::map<std::string, int> lines;
    flatten(node, "", path, out, lines);
    return out;
  }

  /// `lines`: the line of each key flattened so far.
  void flatten(const YAML::Node& map, const std::string& prefix, const std::string& path,
               std::vector<Override>& out, std::map<std::string, int>& lines) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      const std::string key =
          prefix.empty() ? it->first.Scalar() : prefix + "." + it->first.Scalar();
      const std::string where = path + "." + it->first.Scalar();
      const YAML::Node value = it->second;
      if (value.IsMap() && value.size() > 0) {
        flatten(value, key, where, out, lines);
        continue;
      }
      if (!value || value.IsNull() || value.IsMap()) {
        report(value ? value : it->first, where, flowText(value), "expected a value");
        continue;
      }
      Override o{key, flowText(value)};
      // `run.max_time_s: 5` and `run: {max_time_s: 6}` are one key; which one
      // counts would be yaml-cpp's order, not the author's intent.
      const int line = value.Mark().line + 1;
      if (const auto [earlier, added] = lines.emplace(key, line); !added) {
        report(value, where, o.value,
               "'" + key + "' is set twice in this map (also at line " +
                   std::to_string(earlier->second) + ")");
        continue;
      }
      Diagnostic origin;
      origin.source = source_;
      origin.line = line;
      origin.column = value.Mark().column + 1;
      origin.path = where;
      origins_.emplace(setText(o), origin);
      out.push_back(std::move(o));
    }
  }

  std::vector<SweepVariant> variants(const YAML::Node& node) {
    std::vector<SweepVariant> out;
    if (!node) return out;
    if (!node.IsMap() || node.size() == 0) {
      report(node, "overrides", flowText(node),
             "expected a map of variant names to maps of config keys");
      return out;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!isPlainName(name)) {
        report(it->first, "overrides." + name, name, kNameRule);
        continue;
      }
      // yaml-cpp keeps a repeated key: two variants would share one run folder.
      if (std::any_of(out.begin(), out.end(),
                      [&](const SweepVariant& v) { return v.name == name; })) {
        report(it->first, "overrides." + name, name, "listed twice");
        continue;
      }
      out.push_back(SweepVariant{name, settings(it->second, "overrides." + name)});
    }
    return out;
  }

  void paper(const YAML::Node& node, Sweep& sweep) {
    if (!node) return;
    if (!node.IsMap()) {
      report(node, "paper", flowText(node), "expected a map with 'source' and 'values'");
      return;
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (k == "source") {
        if (const auto s = scalar(it->second, "paper.source")) sweep.paper_source = *s;
      } else if (k != "values") {
        report(it->first, "paper." + k, "", "unknown key; known: source, values");
      }
    }
    const YAML::Node values = node["values"];
    if (!values || !values.IsMap()) {
      report(values ? values : node, "paper.values", flowText(values),
             "expected a map: scene -> planner -> metric -> number");
      return;
    }
    auto names = [](const std::vector<SweepAxisEntry>& entries) {
      std::vector<std::string> out;
      for (const auto& e : entries) out.push_back(e.name);
      return out;
    };
    const auto scenes = names(sweep.scenes);
    const auto planners = names(sweep.planners);
    for (auto s = values.begin(); s != values.end(); ++s) {
      const std::string scene = s->first.Scalar();
      const std::string scene_path = "paper.values." + scene;
      if (std::find(scenes.begin(), scenes.end(), scene) == scenes.end()) {
        report(s->first, scene_path, "", "not a scene of this sweep; scenes: " + joinNames(scenes));
        continue;
      }
      if (!s->second.IsMap()) {
        report(s->second, scene_path, flowText(s->second), "expected a map: planner -> metrics");
        continue;
      }
      for (auto p = s->second.begin(); p != s->second.end(); ++p) {
        const std::string planner = p->first.Scalar();
        const std::string planner_path = scene_path + "." + planner;
        if (std::find(planners.begin(), planners.end(), planner) == planners.end()) {
          report(p->first, planner_path, "",
                 "not a planner of this sweep; planners: " + joinNames(planners));
          continue;
        }
        if (!p->second.IsMap()) {
          report(p->second, planner_path, flowText(p->second), "expected a map: metric -> number");
          continue;
        }
        PaperCell& cell = sweep.paper[scene][planner];
        for (auto m = p->second.begin(); m != p->second.end(); ++m) {
          const std::string metric = m->first.Scalar();
          const std::string metric_path = planner_path + "." + metric;
          const auto& known = paperMetricNames();
          if (std::find(known.begin(), known.end(), metric) == known.end()) {
            report(m->first, metric_path, "", "unknown metric; known: " + joinNames(known));
            continue;
          }
          const auto value = numberOf(m->second);
          if (!value) {
            report(m->second, metric_path, flowText(m->second), "expected a finite number");
            continue;
          }
          cell[metric] = *value;
        }
      }
    }
  }

  std::vector<std::string> notes(const YAML::Node& node) {
    std::vector<std::string> out;
    if (!node) return out;
    if (!node.IsSequence()) {
      report(node, "notes", flowText(node), "expected a list of texts");
      return out;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (const auto text = scalar(node[i], "notes[" + std::to_string(i) + "]")) {
        out.push_back(*text);
      }
    }
    return out;
  }

  /// The config of each scene x planner, from the pattern, which must tell
  /// apart every value of an axis that has several.
  std::map<std::pair<std::string, std::string>, fs::path> configFiles(const YAML::Node& root,
                                                                      const Sweep& sweep) {
    std::map<std::pair<std::string, std::string>, fs::path> out;
    const auto pattern = requiredScalar(root, "config");
    if (!pattern) return out;
    const YAML::Node node = root["config"];
    for (std::size_t open = pattern->find('{'); open != std::string::npos;
         open = pattern->find('{', open + 1)) {
      const std::size_t close = pattern->find('}', open);
      const std::string field =
          pattern->substr(open + 1, close == std::string::npos ? close : close - open - 1);
      if (field != "scene" && field != "planner") {
        report(node, "config", *pattern,
               "unknown placeholder {" + field + "}; known: {scene}, {planner}");
        return out;
      }
    }
    const std::pair<std::string, std::size_t> axes[] = {{"scene", sweep.scenes.size()},
                                                        {"planner", sweep.planners.size()}};
    for (const auto& [field, count] : axes) {
      if (count > 1 && pattern->find("{" + field + "}") == std::string::npos) {
        report(node, "config", *pattern,
               "must contain {" + field + "}: the sweep has several " + field + "s");
      }
    }
    for (const auto& scene : sweep.scenes) {
      for (const auto& planner : sweep.planners) {
        fs::path file(
            substitute(substitute(*pattern, "{scene}", scene.name), "{planner}", planner.name));
        if (file.is_relative()) file = base_dir_ / file;
        file = file.lexically_normal();
        std::error_code error;
        if (!fs::is_regular_file(file, error)) {
          report(
              node, "config", *pattern,
              "no config file " + file.string() + " (scene " + scene.name + ", planner " +
                  planner.name +
                  (error && error != std::errc::no_such_file_or_directory ? "; " + error.message()
                                                                          : "") +
                  ")");
          continue;
        }
        out[{scene.name, planner.name}] = file;
      }
    }
    return out;
  }

  /// A plan is held whole (and written as sweep.json): its runs times their
  /// overrides are sized before a run is made.
  static void requirePlanWithinBudget(const Sweep& sweep, const std::vector<SweepVariant>& variants,
                                      const std::vector<Override>& common) {
    constexpr double kBytesPerRun = 1024;  // the run, its paths and its line in sweep.json
    constexpr double kBytesPerOverride = 256;
    const auto overrideBytes = [&](const std::vector<Override>& sets) {
      double bytes = 0;
      for (const Override& o : sets) bytes += kBytesPerOverride + o.path.size() + o.value.size();
      return bytes;
    };
    double per_seed = 0;
    for (const auto& variant : variants) {
      per_seed += kBytesPerRun + overrideBytes(common) + overrideBytes(variant.sets);
    }
    const double runs = static_cast<double>(sweep.scenes.size() * sweep.planners.size() *
                                            variants.size() * sweep.seeds.size());
    const double bytes = per_seed * static_cast<double>(sweep.scenes.size() *
                                                        sweep.planners.size() * sweep.seeds.size());
    requireWithinMemoryBudget(
        bytes, "the sweep's plan",
        formatNumber(runs) + " runs: " + std::to_string(sweep.scenes.size()) + " scenes x " +
            std::to_string(sweep.planners.size()) + " planners x " +
            std::to_string(variants.size()) + " variants x " + std::to_string(sweep.seeds.size()) +
            " seeds, each with its `set` and its variant's overrides",
        "split the sweep (fewer seeds, planners or variants per file) or set a larger budget");
  }

  static std::string substitute(std::string text, const std::string& field,
                                const std::string& value) {
    for (std::size_t at = text.find(field); at != std::string::npos;
         at = text.find(field, at + value.size())) {
      text.replace(at, field.size(), value);
    }
    return text;
  }

  static void expand(Sweep& sweep,
                     const std::map<std::pair<std::string, std::string>, fs::path>& configs,
                     const std::vector<Override>& common) {
    const std::vector<SweepVariant> none{SweepVariant{}};
    const auto& variants = sweep.variants.empty() ? none : sweep.variants;
    requirePlanWithinBudget(sweep, variants, common);
    for (const auto& scene : sweep.scenes) {
      for (const auto& planner : sweep.planners) {
        for (const auto& variant : variants) {
          for (const long long seed : sweep.seeds) {
            SweepRun run;
            run.index = sweep.runs.size();
            run.scene = scene.name;
            run.planner = planner.name;
            run.variant = variant.name;
            run.seed = seed;
            run.config = configs.at({scene.name, planner.name});
            run.sets = common;
            run.sets.insert(run.sets.end(), variant.sets.begin(), variant.sets.end());
            run.dir = fs::path("runs") / scene.name / planner.name;
            if (!variant.name.empty()) run.dir /= variant.name;
            run.dir /= "seed_" + std::to_string(seed);
            sweep.runs.push_back(std::move(run));
          }
        }
      }
    }
  }

  std::string source_;
  fs::path base_dir_;
  std::vector<Diagnostic> diagnostics_;
  std::map<std::string, Diagnostic> origins_;
};

Sweep parseSweepText(const std::string& text, const std::string& source, const fs::path& base_dir) {
  return SweepParser(source, base_dir).parse(parseYamlDocument(text, source));
}

}  // namespace

Sweep loadSweep(const fs::path& file) {
  Sweep sweep =
      parseSweepText(readYamlFile(file, "sweep"), file.string(), fs::absolute(file).parent_path());
  sweep.file = file;
  return sweep;
}

Sweep loadSweepText(const std::string& text, const std::string& source_name,
                    const fs::path& base_dir) {
  return parseSweepText(text, source_name, fs::absolute(base_dir));
}

void validateSweepConfigs(const Sweep& sweep, PluginHost& host) {
  const ParamSpecs schema = experimentSchema();
  std::vector<Diagnostic> diagnostics;
  std::set<std::string> seen_configs, seen_diagnostics;
  for (const SweepRun& run : sweep.runs) {
    const std::string key = run.config.string() + "\n" + setsJson(run.sets).dump();
    if (!seen_configs.insert(key).second) continue;
    try {
      checkRunInputs(loadConfig(run.config, run.sets, schema, host), host);
    } catch (const ConfigError& e) {
      for (Diagnostic d : e.diagnostics()) {
        const auto origin = sweep.set_origins.find(d.source);
        if (origin != sweep.set_origins.end()) {
          d.source = origin->second.source;
          d.line = origin->second.line;
          d.column = origin->second.column;
          d.path = origin->second.path;
        }
        // A `set` shared by several configs is one mistake: reported once.
        if (!seen_diagnostics.insert(d.format()).second) continue;
        if (origin != sweep.set_origins.end()) {
          d.rule += " (with config " + run.config.string() + ")";
        }
        diagnostics.push_back(std::move(d));
      }
    } catch (const InputError& e) {
      // Scene, robot, plugin and cross-parameter errors name their key in the text;
      // anything else is a plugin's bug, not the sweep's input (`surfscout` exits 3).
      const std::string sets = run.sets.empty() ? "" : " with " + setsJson(run.sets).dump();
      Diagnostic d{run.config.string(), 0, 0, "", "", e.what() + sets};
      if (seen_diagnostics.insert(d.format()).second) diagnostics.push_back(std::move(d));
    }
  }
  if (!diagnostics.empty()) throw ConfigError(std::move(diagnostics));
}

}  // namespace surfscout
