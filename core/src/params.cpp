#include "surfscout/params.hpp"

#include <cmath>
#include <sstream>

namespace surfscout {
namespace {

std::string formatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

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

ParamSpecs& ParamSpecs::add(ParamSpec spec) {
  if (find(spec.name)) throw ParamError("parameter '" + spec.name + "' declared twice");
  if (spec.name.empty() || spec.name == "type") {
    throw ParamError("parameter name '" + spec.name + "' is reserved or empty");
  }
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

ParamSpecs& ParamSpecs::requiredList(std::string name, std::size_t size, std::string unit,
                                     std::string doc) {
  ParamSpec spec = makeSpec(std::move(name), ParamType::kDoubleList, std::move(doc));
  spec.list_size = size;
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
    throw ParamError((owner.empty() ? std::string("<root>") : owner) + ": no parameter '" + name +
                     "'");
  }
  return it->second;
}

namespace {
template <class T>
const T& get(const ParamValue& value, const std::string& owner, const std::string& name,
             const char* type) {
  if (const T* typed = std::get_if<T>(&value)) return *typed;
  throw ParamError(owner + "." + name + " is not of type " + type);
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
