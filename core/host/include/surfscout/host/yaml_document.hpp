#pragma once
// One YAML document from a text, the way every surfscout file is read.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

namespace surfscout {

/// Parses `text` as exactly one YAML document (an empty text is a null
/// node). Throws ConfigError naming `source` (and the line and column) on a
/// syntax error or when the text holds more than one document: yaml-cpp's
/// Load would silently keep only the first.
YAML::Node parseYamlDocument(const std::string& text, const std::string& source);

/// The text of the `kind` file (a config, a sweep) at `file`. Throws
/// ConfigError naming the file when it is a folder or cannot be opened.
std::string readYamlFile(const std::filesystem::path& file, const std::string& kind);

}  // namespace surfscout
