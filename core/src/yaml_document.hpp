#pragma once
// One YAML document from a text, the way every surfscout file is read.
#include <yaml-cpp/yaml.h>

#include <string>

namespace surfscout {

/// Parses `text` as exactly one YAML document (an empty text is a null
/// node). Throws ConfigError naming `source` (and the line and column) on a
/// syntax error or when the text holds more than one document: yaml-cpp's
/// Load would silently keep only the first.
YAML::Node parseYamlDocument(const std::string& text, const std::string& source);

}  // namespace surfscout
