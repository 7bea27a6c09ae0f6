#include "surfscout/host/yaml_document.hpp"

#include <fstream>
#include <vector>

#include "surfscout/host/config.hpp"
#include "surfscout/sdk/files.hpp"

namespace surfscout {

std::string readYamlFile(const std::filesystem::path& file, const std::string& kind) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) {
    throw ConfigError(
        {Diagnostic{file.string(), 0, 0, "", "", "is a folder, not a " + kind + " file"}});
  }
  if (!std::ifstream(file)) {
    throw ConfigError(
        {Diagnostic{file.string(), 0, 0, "", "", "cannot open the " + kind + " file"}});
  }
  return readFileLimited(file, kMaxTextInputBytes, kind + " file");
}

YAML::Node parseYamlDocument(const std::string& text, const std::string& source) {
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError({Diagnostic{source, e.mark.line + 1, e.mark.column + 1, "", "",
                                  "YAML syntax error: " + e.msg}});
  }
  // A trailing '---' (or '...') adds an empty document; only content counts.
  while (documents.size() > 1 && documents.back().IsNull()) documents.pop_back();
  if (documents.size() > 1) {
    const YAML::Mark mark = documents[1].Mark();
    throw ConfigError({Diagnostic{source, mark.line + 1, mark.column + 1, "", "",
                                  "a second YAML document ('---'): the file must hold one"}});
  }
  return documents.empty() ? YAML::Node() : documents.front();
}

}  // namespace surfscout
