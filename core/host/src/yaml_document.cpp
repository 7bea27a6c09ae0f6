#include "surfscout/host/yaml_document.hpp"

#include <fstream>
#include <map>
#include <string>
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

namespace {

/// yaml-cpp keeps a key given twice and answers with the first: a config or
/// sweep file saying `seeds:` twice would run what its reader did not mean.
void reportDuplicateKeys(const YAML::Node& node, const std::string& path, const std::string& source,
                         std::vector<Diagnostic>& out) {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      reportDuplicateKeys(node[i], path + "[" + std::to_string(i) + "]", source, out);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    const std::string child = path.empty() ? key : path + "." + key;
    const YAML::Mark mark = it->first.Mark();
    if (const auto [at, fresh] = first_line.emplace(key, mark.line + 1); !fresh) {
      out.push_back(Diagnostic{
          source, mark.line + 1, mark.column + 1, child, "",
          "key given twice (first on line " + std::to_string(at->second) + "); give it once"});
    }
    reportDuplicateKeys(it->second, child, source, out);
  }
}

}  // namespace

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
  if (documents.empty()) return YAML::Node();
  std::vector<Diagnostic> duplicates;
  reportDuplicateKeys(documents.front(), "", source, duplicates);
  if (!duplicates.empty()) throw ConfigError(std::move(duplicates));
  return documents.front();
}

}  // namespace surfscout
