// The resolved tree as YAML: what config.resolved.yaml holds beside every
// result (config.hpp's toYaml).
#include <yaml-cpp/yaml.h>

#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "surfscout/host/config.hpp"

namespace surfscout {
namespace {

void emit(YAML::Emitter& out, const ParamSet& params);

void emitValue(YAML::Emitter& out, const ParamValue& value) {
  std::visit(
      [&out](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, PluginChoice>) {
          out << YAML::BeginMap << YAML::Key << "type" << YAML::Value << v.type;
          if (v.params) {
            for (const auto& [key, child] : v.params->values) {
              out << YAML::Key << key << YAML::Value;
              emitValue(out, child);
            }
          }
          out << YAML::EndMap;
        } else if constexpr (std::is_same_v<T, Section>) {
          emit(out, *v.params);
        } else if constexpr (std::is_same_v<T, std::vector<double>> ||
                             std::is_same_v<T, std::vector<std::string>>) {
          out << YAML::Flow << YAML::BeginSeq;
          for (const auto& item : v) out << item;
          out << YAML::EndSeq;
        } else {
          out << v;
        }
      },
      value);
}

void emit(YAML::Emitter& out, const ParamSet& params) {
  out << YAML::BeginMap;
  for (const auto& [key, value] : params.values) {
    out << YAML::Key << key << YAML::Value;
    emitValue(out, value);
  }
  out << YAML::EndMap;
}

}  // namespace

std::string toYaml(const ParamSet& params) {
  YAML::Emitter out;
  emit(out, params);
  return std::string(out.c_str()) + "\n";
}

}  // namespace surfscout
