#include "config_validator.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "surfscout/sdk/plugin_defaults.hpp"

namespace surfscout {
namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::optional<double> parseDouble(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> parseInt(const std::string& text) {
  long long value = 0;
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return value;
}

}  // namespace

std::string describe(const YAML::Node& node) {
  if (!node || node.IsNull()) return "null";
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "<list>";
  return "<map>";
}

void Validator::report(const YAML::Node& node, const std::string& path, std::string value,
                       std::string rule) {
  Diagnostic d;
  d.path = path;
  d.value = std::move(value);
  d.rule = std::move(rule);
  if (const auto* set = overrideFor(path)) {
    d.source = *set;
  } else {
    d.source = source_;
    if (node && node.Mark().line >= 0) {
      d.line = node.Mark().line + 1;
      d.column = node.Mark().column + 1;
    }
  }
  diagnostics_.push_back(std::move(d));
}

ParamSet Validator::validateMap(const YAML::Node& node, const ParamSpecs& specs,
                                const std::string& path, bool has_type_key) {
  ParamSet out;
  out.owner = path;
  const bool absent = !node || node.IsNull();
  if (!absent && !node.IsMap()) {
    report(node, path, describe(node), "expected a map");
    return out;
  }
  std::set<std::string> seen;
  if (!absent) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string key = it->first.Scalar();
      const std::string key_path = joinParamPath(path, key);
      if (!seen.insert(key).second) {
        report(it->first, key_path, "", "duplicate key");
        continue;
      }
      if (has_type_key && key == "type") continue;
      if (!specs.find(key)) report(it->first, key_path, "", unknownKeyRule(key, specs));
    }
  }
  for (const auto& spec : specs.specs()) {
    const std::string key_path = joinParamPath(path, spec.name);
    const YAML::Node child = absent ? YAML::Node() : node[spec.name];
    if (child.IsDefined() && !absent && child.IsNull() && spec.type == ParamType::kPlugin) {
      // `planner: ~` or `--set planner=null` would otherwise swap in the
      // default plugin without a word.
      report(child, key_path, "null",
             spec.rule() + "; leave the key out to get the default ('" +
                 std::get<PluginChoice>(*spec.default_value).type + "')");
    } else if (child.IsDefined() && !absent) {
      recordLocation(child, key_path);
      if (auto value = validateValue(child, spec, key_path)) out.values[spec.name] = *value;
    } else if (spec.type == ParamType::kPlugin || spec.type == ParamType::kSection) {
      if (auto value = validateValue(YAML::Node(), spec, key_path)) {
        out.values[spec.name] = *value;
      }
    } else if (spec.default_value) {
      out.values[spec.name] = *spec.default_value;
    } else {
      report(node, key_path, "", "missing required key (" + spec.rule() + ")");
    }
  }
  return out;
}

const std::string* Validator::overrideFor(const std::string& path) const {
  const std::string* best = nullptr;
  std::size_t best_length = 0;
  for (const auto& [set_path, text] : overrides_) {
    if ((path == set_path || path.starts_with(set_path + ".") ||
         path.starts_with(set_path + "[")) &&
        (best == nullptr || set_path.size() > best_length)) {
      best = &text;
      best_length = set_path.size();
    }
  }
  return best;
}

void Validator::recordLocation(const YAML::Node& node, const std::string& path) {
  if (const auto* set = overrideFor(path)) {
    locations_[path] = *set;
  } else if (node.Mark().line >= 0) {
    locations_[path] = source_ + ":" + std::to_string(node.Mark().line + 1) + ":" +
                       std::to_string(node.Mark().column + 1);
  }
}

std::string Validator::unknownKeyRule(const std::string& key, const ParamSpecs& specs) const {
  std::string known, closest;
  std::size_t best = 3;  // suggest only near misses
  for (const auto& spec : specs.specs()) {
    known += (known.empty() ? "" : ", ") + spec.name;
    if (const std::size_t d = editDistance(key, spec.name); d < best) {
      best = d;
      closest = spec.name;
    }
  }
  std::string rule = "unknown key";
  if (!closest.empty()) rule += " (did you mean '" + closest + "'?)";
  return rule + "; known keys: " + (known.empty() ? "(none)" : known);
}

bool Validator::checkRange(const YAML::Node& node, const ParamSpec& spec, const std::string& path,
                           long double x, const std::string& text) {
  if ((spec.min && x < static_cast<long double>(*spec.min)) ||
      (spec.max && x > static_cast<long double>(*spec.max))) {
    report(node, path, text, "out of range: " + spec.rule());
    return false;
  }
  return true;
}

std::optional<ParamValue> Validator::validateValue(const YAML::Node& node, const ParamSpec& spec,
                                                   const std::string& path) {
  const bool scalar = node && node.IsScalar();
  const std::string text = describe(node);
  switch (spec.type) {
    case ParamType::kBool:
      if (scalar && (text == "true" || text == "false")) return text == "true";
      break;
    case ParamType::kInt:
      if (scalar) {
        if (auto x = parseInt(text)) {
          if (!checkRange(node, spec, path, static_cast<long double>(*x), text)) {
            return std::nullopt;
          }
          return *x;
        }
      }
      break;
    case ParamType::kDouble:
      if (scalar) {
        if (auto x = parseDouble(text)) {
          if (!checkRange(node, spec, path, *x, text)) return std::nullopt;
          return *x;
        }
      }
      break;
    case ParamType::kString:
      if (scalar) {
        if (!spec.allowed.empty() &&
            std::find(spec.allowed.begin(), spec.allowed.end(), text) == spec.allowed.end()) {
          report(node, path, text, "not allowed: " + spec.rule());
          return std::nullopt;
        }
        return text;
      }
      break;
    case ParamType::kPath:
      if (scalar) return resolvePath(text, path);
      break;
    case ParamType::kDoubleList:
      return validateList(node, spec, path);
    case ParamType::kStringList:
      if (node && node.IsSequence()) {
        std::vector<std::string> items;
        bool ok = true;
        for (std::size_t i = 0; i < node.size(); ++i) {
          if (!node[i].IsScalar()) {
            report(node[i], path + "[" + std::to_string(i) + "]", describe(node[i]),
                   "expected a string");
            ok = false;
          } else {
            items.push_back(node[i].Scalar());
          }
        }
        if (ok) return items;
        return std::nullopt;
      }
      break;
    case ParamType::kPlugin:
      return validatePlugin(node, spec, path);
    case ParamType::kSection:
      return Section{std::make_shared<const ParamSet>(
          validateMap(node, *spec.section, path, /*has_type_key=*/false))};
  }
  report(node, path, text, spec.rule());
  return std::nullopt;
}

std::string Validator::resolvePath(const std::string& text, const std::string& path) const {
  // Empty means "the bundled default"; "builtin:NAME" names a generated resource.
  if (text.empty() || text.starts_with("builtin:")) return text;
  std::filesystem::path p(text);
  if (p.is_absolute()) return p.lexically_normal().string();
  const std::filesystem::path base =
      overrideFor(path) ? std::filesystem::current_path() : base_dir_;
  return (base / p).lexically_normal().string();
}

std::optional<ParamValue> Validator::validateList(const YAML::Node& node, const ParamSpec& spec,
                                                  const std::string& path) {
  if (!node || !node.IsSequence()) {
    report(node, path, describe(node), spec.rule());
    return std::nullopt;
  }
  if (spec.list_size && node.size() != spec.list_size) {
    report(node, path, "<list of " + std::to_string(node.size()) + ">", spec.rule());
    return std::nullopt;
  }
  std::vector<double> items;
  bool ok = true;
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string item_path = path + "[" + std::to_string(i) + "]";
    auto x = node[i].IsScalar() ? parseDouble(node[i].Scalar()) : std::nullopt;
    if (!x) {
      report(node[i], item_path, describe(node[i]), spec.rule());
      ok = false;
    } else if (!checkRange(node[i], spec, item_path, *x, node[i].Scalar())) {
      ok = false;
    } else {
      items.push_back(*x);
    }
  }
  if (!ok) return std::nullopt;
  return items;
}

std::optional<ParamValue> Validator::validatePlugin(const YAML::Node& node, const ParamSpec& spec,
                                                    const std::string& path) {
  const bool absent = !node || node.IsNull();
  if (!absent && !node.IsMap()) {
    report(node, path, describe(node), spec.rule());
    return std::nullopt;
  }
  std::string type = std::get<PluginChoice>(*spec.default_value).type;
  const bool has_type = !absent && node["type"];
  // A fresh node, not an assignment: yaml-cpp's operator= writes through to
  // the node referred to.
  const YAML::Node type_node = has_type ? node["type"] : node;
  if (has_type) {
    if (!type_node.IsScalar()) {
      report(type_node, joinParamPath(path, "type"), describe(type_node), "expected a plugin name");
      return std::nullopt;
    }
    type = type_node.Scalar();
  }
  if (type.empty()) {
    report(node, joinParamPath(path, "type"), "", "missing required key (" + spec.rule() + ")");
    return std::nullopt;
  }
  const PluginInfo* info = registry_.find(spec.plugin_interface, type);
  if (!info && loading_ == PluginLoading::kNone) {
    unchecked_.push_back(spec.plugin_interface + " '" + type + "' (" + path + ")");
    return PluginChoice{type, std::make_shared<ParamSet>()};
  }
  if (!info) {
    std::string known;
    for (const auto& name : registry_.names(spec.plugin_interface)) {
      known += (known.empty() ? "" : ", ") + name;
    }
    report(type_node, joinParamPath(path, "type"), type,
           "unknown " + spec.plugin_interface +
               " plugin; known: " + (known.empty() ? "(none loaded)" : known));
    return std::nullopt;
  }
  // Only defaults can nest without end (YAML text is finite): A's default
  // nested plugin B whose default nested plugin is A again.
  const std::string key = spec.plugin_interface + " '" + type + "'";
  if (absent) {
    if (const auto cycle = defaultCycle(default_chain_, key)) {
      report(node, path, type,
             "the defaults nest without end (" + *cycle + "); give " + path +
                 " explicitly, or fix the plugins' declared defaults");
      return std::nullopt;
    }
    default_chain_.push_back(key);
  }
  auto params = std::make_shared<ParamSet>(validateMap(node, info->params, path, true));
  if (absent) default_chain_.pop_back();
  return PluginChoice{type, std::move(params)};
}

}  // namespace surfscout
