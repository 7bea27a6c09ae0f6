#include "surfscout/sdk/params.hpp"
#include "surfscout/sdk/format.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>

namespace surfscout {
namespace {

std::string rangeText(const ParamSpec& spec) {
  // An integer's bounds in full: "9.0072e+15" does not tell where 2^53 ends.
  const auto bound = [&spec](double x) {
    return spec.type == ParamType::kInt && std::abs(x) < 1e18
               ? std::to_string(static_cast<long long>(x))
               : formatNumber(x);
  };
  if (spec.min && spec.max) return " in [" + bound(*spec.min) + ", " + bound(*spec.max) + "]";
  if (spec.min) return " >= " + bound(*spec.min);
  if (spec.max) return " <= " + bound(*spec.max);
  return "";
}

std::string unitText(const ParamSpec& spec) { return spec.unit.empty() ? "" : " " + spec.unit; }

}  // namespace

const char* toString(ParamType type) {
  switch (type) {
    case ParamType::kBool:
      return "bool";
    case ParamType::kInt:
      return "int";
    case ParamType::kDouble:
      return "double";
    case ParamType::kString:
      return "string";
    case ParamType::kPath:
      return "path";
    case ParamType::kDoubleList:
      return "list<double>";
    case ParamType::kStringList:
      return "list<string>";
    case ParamType::kPlugin:
      return "plugin";
    case ParamType::kSection:
      return "section";
  }
  return "?";
}

std::string ParamSpec::rule() const {
  switch (type) {
    case ParamType::kBool:
      return "expected true or false";
    case ParamType::kInt:
      return "expected an integer" + rangeText(*this) + unitText(*this);
    case ParamType::kDouble:
      return "expected a finite number" + rangeText(*this) + unitText(*this);
    case ParamType::kString: {
      if (allowed.empty()) return "expected a string";
      std::string text = "expected one of {";
      for (std::size_t i = 0; i < allowed.size(); ++i) {
        text += (i ? ", " : "") + allowed[i];
      }
      return text + "}";
    }
    case ParamType::kPath:
      return "expected a file path";
    case ParamType::kDoubleList: {
      std::string text = "expected a list of ";
      text += list_size ? std::to_string(list_size) + " " : "";
      return text + "finite numbers" + rangeText(*this) + unitText(*this);
    }
    case ParamType::kStringList:
      return "expected a list of strings";
    case ParamType::kPlugin:
      return "expected a map with `type:` naming a " + plugin_interface + " plugin";
    case ParamType::kSection:
      return "expected a map";
  }
  return "";
}

std::string joinParamPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

// A config key and a --set path segment: a dot would split it, a space or a
// leading digit would not survive YAML unquoted.
bool isIdentifier(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) {
    return false;
  }
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

namespace {

bool inRange(const ParamSpec& spec, double x) {
  return std::isfinite(x) && !(spec.min && x < *spec.min) && !(spec.max && x > *spec.max);
}

// A default the validator would refuse makes the written config.resolved.yaml
// fail to load again, and blames the user for the plugin's declaration.
void checkDeclaration(const ParamSpec& spec) {
  const auto fail = [&spec](const std::string& what) {
    throw ParamError("parameter '" + spec.name + "': " + what);
  };
  if ((spec.min && std::isnan(*spec.min)) || (spec.max && std::isnan(*spec.max))) {
    fail("a bound is NaN");
  }
  if (spec.min && spec.max && *spec.min > *spec.max) {
    fail("min " + formatNumber(*spec.min) + " is above max " + formatNumber(*spec.max));
  }
  if (!spec.default_value) return;
  const ParamValue& value = *spec.default_value;
  switch (spec.type) {
    case ParamType::kInt:
      if (!inRange(spec, static_cast<double>(std::get<long long>(value)))) {
        fail("default " + std::to_string(std::get<long long>(value)) + " breaks its own rule (" +
             spec.rule() + ")");
      }
      break;
    case ParamType::kDouble:
      if (!inRange(spec, std::get<double>(value))) {
        fail("default " + formatNumber(std::get<double>(value)) + " breaks its own rule (" +
             spec.rule() + ")");
      }
      break;
    case ParamType::kString: {
      const auto& text = std::get<std::string>(value);
      if (!spec.allowed.empty() &&
          std::find(spec.allowed.begin(), spec.allowed.end(), text) == spec.allowed.end()) {
        fail("default '" + text + "' breaks its own rule (" + spec.rule() + ")");
      }
      break;
    }
    case ParamType::kDoubleList: {
      // A sized list with an empty default would be written as [] into
      // config.resolved.yaml, which then fails to load: a list that may be left
      // out has size 0 and its owner checks the length (as scene.box_min_m).
      const auto& list = std::get<std::vector<double>>(value);
      const bool size_ok = spec.list_size == 0 || list.size() == spec.list_size;
      if (!size_ok ||
          !std::all_of(list.begin(), list.end(), [&](double x) { return inRange(spec, x); })) {
        std::string shown;
        for (const double x : list) shown += (shown.empty() ? "" : ", ") + formatNumber(x);
        fail("default [" + shown + "] breaks its own rule (" + spec.rule() + ")");
      }
      break;
    }
    case ParamType::kPlugin:
      if (std::get<PluginChoice>(value).type.empty()) fail("no default plugin named");
      break;
    default:
      break;
  }
}

}  // namespace

ParamSpecs& ParamSpecs::add(ParamSpec spec) {
  if (find(spec.name)) throw ParamError("parameter '" + spec.name + "' declared twice");
  if (spec.name == "type") throw ParamError("parameter name 'type' is reserved");
  if (!isIdentifier(spec.name)) {
    throw ParamError("parameter name '" + spec.name +
                     "': expected letters, digits and '_', not starting with a digit");
  }
  checkDeclaration(spec);
  specs_.push_back(std::move(spec));
  return *this;
}

namespace {
ParamSpec makeSpec(std::string name, ParamType type, std::string doc) {
  ParamSpec spec;
  spec.name = std::move(name);
  spec.type = type;
  spec.doc = std::move(doc);
  return spec;
}
}  // namespace

ParamSpecs& ParamSpecs::boolean(std::string name, bool def, std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kBool, std::move(doc));
  spec.default_value = def;
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::integer(std::string name, long long def, std::optional<double> min,
                                std::optional<double> max, std::string unit, std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kInt, std::move(doc));
  spec.default_value = def;
  spec.min = min;
  spec.max = max;
  spec.unit = std::move(unit);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::real(std::string name, double def, std::optional<double> min,
                             std::optional<double> max, std::string unit, std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kDouble, std::move(doc));
  spec.default_value = def;
  spec.min = min;
  spec.max = max;
  spec.unit = std::move(unit);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::text(std::string name, std::string def, std::vector<std::string> allowed,
                             std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kString, std::move(doc));
  spec.default_value = std::move(def);
  spec.allowed = std::move(allowed);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::requiredText(std::string name, std::string doc) {
  return add(makeSpec(std::move(name), ParamType::kString, std::move(doc)));
}

ParamSpecs& ParamSpecs::path(std::string name, std::string def, std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kPath, std::move(doc));
  spec.default_value = std::move(def);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::textList(std::string name, std::vector<std::string> def, std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kStringList, std::move(doc));
  spec.default_value = std::move(def);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::list(std::string name, std::vector<double> def, std::size_t size,
                             std::optional<double> min, std::optional<double> max, std::string unit,
                             std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kDoubleList, std::move(doc));
  spec.default_value = std::move(def);
  spec.list_size = size;
  spec.min = min;
  spec.max = max;
  spec.unit = std::move(unit);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::plugin(std::string name, std::string interface, std::string default_type,
                               std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kPlugin, std::move(doc));
  spec.default_value = PluginChoice{std::move(default_type), nullptr};
  spec.plugin_interface = std::move(interface);
  return add(std::move(spec));
}

ParamSpecs& ParamSpecs::section(std::string name, ParamSpecs nested, std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kSection, std::move(doc));
  spec.default_value = Section{nullptr};
  spec.section = std::make_shared<const ParamSpecs>(std::move(nested));
  return add(std::move(spec));
}

const ParamSpec* ParamSpecs::find(const std::string& name) const {
  for (const auto& spec : specs_) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

const ParamValue& ParamSet::at(const std::string& name) const {
  auto it = values.find(name);
  if (it == values.end()) {
    throw ParamAccessError(
        (owner.empty() ? std::string("<root>") : owner) + ": the code reads parameter '" + name +
        "', which is not declared (a bug in the plugin or the core, not in the config)");
  }
  return it->second;
}

namespace {
template <class T>
const T& get(const ParamValue& value, const std::string& owner, const std::string& name,
             const char* type) {
  if (const T* typed = std::get_if<T>(&value)) return *typed;
  throw ParamAccessError(
      owner + "." + name + " is read as " + type +
      ", which is not its declared type (a bug in the plugin or the core, not in the config)");
}
}  // namespace

bool ParamSet::getBool(const std::string& name) const {
  return get<bool>(at(name), owner, name, "bool");
}
long long ParamSet::getInt(const std::string& name) const {
  return get<long long>(at(name), owner, name, "int");
}
double ParamSet::getDouble(const std::string& name) const {
  return get<double>(at(name), owner, name, "double");
}
const std::string& ParamSet::getString(const std::string& name) const {
  return get<std::string>(at(name), owner, name, "string");
}
const std::vector<double>& ParamSet::getList(const std::string& name) const {
  return get<std::vector<double>>(at(name), owner, name, "list<double>");
}
const std::vector<std::string>& ParamSet::getTextList(const std::string& name) const {
  return get<std::vector<std::string>>(at(name), owner, name, "list<string>");
}
const PluginChoice& ParamSet::getPlugin(const std::string& name) const {
  return get<PluginChoice>(at(name), owner, name, "plugin");
}
const ParamSet& ParamSet::getSection(const std::string& name) const {
  return *get<Section>(at(name), owner, name, "section").params;
}

}  // namespace surfscout
