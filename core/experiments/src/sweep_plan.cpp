#include "surfscout/experiments/sweep_plan.hpp"

#include <cstddef>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "sweep_internal.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const char* const kPlanFileName = "sweep.json";

json axisJson(const std::vector<SweepAxisEntry>& entries) {
  json out = json::array();
  for (const auto& e : entries) out.push_back(json{{"name", e.name}, {"label", e.label}});
  return out;
}

/// Reads sweep.json's fields by name, so that a hand-edited plan's mistake
/// names its field (`runs[3].seed`) rather than nlohmann's exception id.
class PlanReader {
 public:
  explicit PlanReader(std::string file) : file_(std::move(file)) {}

  const json& at(const json& object, const std::string& key, const std::string& where) const {
    const std::string field = join(where, key);
    if (!object.is_object()) fail(where.empty() ? "the plan" : where, object, "expected an object");
    if (!object.contains(key)) fail(field, "missing");
    return object.at(key);
  }

  const json& list(const json& object, const std::string& key, const std::string& where) const {
    const json& value = at(object, key, where);
    if (!value.is_array()) fail(join(where, key), value, "expected a list");
    return value;
  }

  template <typename T>
  T get(const json& object, const std::string& key, const std::string& where) const {
    const json& value = at(object, key, where);
    try {
      return value.get<T>();
    } catch (const json::exception& e) {
      // "[json.exception.type_error.302] type must be number, but is string"
      const std::string what = e.what();
      const auto bracket = what.find("] ");
      fail(join(where, key), value, bracket == std::string::npos ? what : what.substr(bracket + 2));
    }
  }

  std::vector<Override> sets(const json& object, const std::string& where) const {
    std::vector<Override> out;
    const json& list_json = list(object, "sets", where);
    for (std::size_t i = 0; i < list_json.size(); ++i) {
      const std::string field = join(where, "sets") + "[" + std::to_string(i) + "]";
      if (!list_json[i].is_string()) fail(field, list_json[i], "expected a key=value text");
      try {
        out.push_back(parseOverride(list_json[i].get<std::string>()));
      } catch (const ConfigError& e) {
        fail(field, list_json[i], e.what());
      }
    }
    return out;
  }

  std::vector<SweepAxisEntry> axis(const json& plan, const std::string& key) const {
    std::vector<SweepAxisEntry> out;
    const json& entries = list(plan, key, "");
    for (std::size_t i = 0; i < entries.size(); ++i) {
      const std::string where = key + "[" + std::to_string(i) + "]";
      out.push_back({get<std::string>(entries[i], "name", where),
                     get<std::string>(entries[i], "label", where)});
    }
    return out;
  }

  [[noreturn]] void fail(const std::string& field, const std::string& rule) const {
    throw SweepError(file_ + ": " + field + ": " + rule);
  }

  [[noreturn]] void fail(const std::string& field, const json& value,
                         const std::string& rule) const {
    constexpr std::size_t kMaxShown = 60;
    std::string shown = value.dump();
    if (shown.size() > kMaxShown) shown = shown.substr(0, kMaxShown) + "...";
    fail(field + " = " + shown, rule);
  }

 private:
  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  std::string file_;
};

}  // namespace

std::string sweepPlanJson(const Sweep& sweep) {
  json plan;
  plan["format"] = "surfscout-sweep-plan";
  plan["version"] = 1;
  plan["name"] = sweep.name;
  plan["sweep_file"] = sweep.file.empty() ? "" : fs::absolute(sweep.file).string();
  plan["base_dir"] = sweep.base_dir.string();
  plan["scenes"] = axisJson(sweep.scenes);
  plan["planners"] = axisJson(sweep.planners);
  plan["variants"] = json::array();
  for (const auto& v : sweep.variants) {
    plan["variants"].push_back(json{{"name", v.name}, {"sets", setsJson(v.sets)}});
  }
  plan["seeds"] = sweep.seeds;
  plan["paper_source"] = sweep.paper_source;
  plan["paper"] = sweep.paper;
  plan["notes"] = sweep.notes;
  plan["runs"] = json::array();
  for (const SweepRun& run : sweep.runs) {
    json r = runIdentity(run);
    r["index"] = run.index;
    r["config"] = run.config.string();
    r["dir"] = run.dir.string();
    plan["runs"].push_back(std::move(r));
  }
  return plan.dump(2) + "\n";
}

fs::path sweepPlanFile(const fs::path& out_dir) { return out_dir / kPlanFileName; }

Sweep readSweepPlan(const fs::path& out_dir) {
  const fs::path file = sweepPlanFile(out_dir);
  const auto plan = readJson(file);
  if (!plan) {
    throw SweepError(file.string() +
                     ": missing or not JSON; run `surfscout sweep SWEEP.yaml --out " +
                     out_dir.string() + "` (or --emit slurm) first");
  }
  const PlanReader read(file.string());
  if (plan->value("format", json()) != "surfscout-sweep-plan" ||
      plan->value("version", json()) != 1) {
    throw SweepError(file.string() + ": not a version 1 surfscout sweep plan");
  }
  Sweep sweep;
  sweep.name = read.get<std::string>(*plan, "name", "");
  sweep.base_dir = read.get<std::string>(*plan, "base_dir", "");
  sweep.scenes = read.axis(*plan, "scenes");
  sweep.planners = read.axis(*plan, "planners");
  const json& variants = read.list(*plan, "variants", "");
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const std::string where = "variants[" + std::to_string(i) + "]";
    sweep.variants.push_back(SweepVariant{read.get<std::string>(variants[i], "name", where),
                                          read.sets(variants[i], where)});
  }
  sweep.seeds = read.get<std::vector<long long>>(*plan, "seeds", "");
  sweep.paper_source = read.get<std::string>(*plan, "paper_source", "");
  sweep.paper = read.get<decltype(sweep.paper)>(*plan, "paper", "");
  sweep.notes = read.get<std::vector<std::string>>(*plan, "notes", "");
  std::set<std::string> dirs;
  const json& runs = read.list(*plan, "runs", "");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const json& r = runs[i];
    const std::string where = "runs[" + std::to_string(i) + "]";
    SweepRun run;
    run.index = read.get<std::size_t>(r, "index", where);
    run.scene = read.get<std::string>(r, "scene", where);
    run.planner = read.get<std::string>(r, "planner", where);
    run.variant = read.get<std::string>(r, "variant", where);
    run.seed = read.get<long long>(r, "seed", where);
    run.config = read.get<std::string>(r, "config", where);
    run.sets = read.sets(r, where);
    run.dir = read.get<std::string>(r, "dir", where);
    if (run.index != i) read.fail(where + ".index", r.at("index"), "runs out of order");
    // The plan is a file anyone can edit: a run folder must stay inside OUT.
    const fs::path dir = run.dir.lexically_normal();
    if (run.dir.empty() || run.dir.is_absolute() || dir.empty() || *dir.begin() == ".." ||
        dir == ".") {
      read.fail(where + ".dir", r.at("dir"), "must be a relative path inside the sweep folder");
    }
    if (!dirs.insert(dir.string()).second) {
      read.fail(where + ".dir", r.at("dir"), "already the folder of an earlier run");
    }
    sweep.runs.push_back(std::move(run));
  }
  return sweep;
}

}  // namespace surfscout
