#include "surfscout/host/yaml_document.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <fstream>
#include <map>
#include <optional>
#include <sstream>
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

/// Where the parser stopped making progress: yaml-cpp 0.7 (Debian 12) yields
/// an empty document at a token it cannot place, again and again, so that
/// YAML::LoadAll never returns and fills the memory (yaml-cpp PR #1319; found
/// by tests/fuzz).
struct StuckParser {
  YAML::Mark mark;
};

/// Counts a document's events and keeps the first one's place.
class DocumentProbe final : public YAML::EventHandler {
 public:
  bool empty() const { return events_ == 0 || (events_ == 1 && only_null_); }
  const YAML::Mark& first() const { return first_; }

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { note(mark, true); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { note(mark, false); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    note(mark, false);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    note(mark, false);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    note(mark, false);
  }
  void OnMapEnd() override {}

 private:
  void note(const YAML::Mark& mark, bool is_null) {
    if (events_++ == 0) first_ = mark;
    only_null_ = only_null_ && is_null;
  }
  int events_ = 0;
  bool only_null_ = true;
  YAML::Mark first_ = YAML::Mark::null_mark();
};

/// The place of a second document with content, if any (a trailing '---' or
/// '...' adds an empty one, which does not count). Throws StuckParser where
/// the parser yields empty documents without moving on, and what yaml-cpp
/// throws for a syntax error.
std::optional<YAML::Mark> secondDocument(const std::string& text) {
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  bool first = true;
  std::optional<int> last_empty_pos;
  // Every document takes at least one byte, so more than this is no progress.
  for (std::size_t round = 0; round <= text.size() + 1; ++round) {
    DocumentProbe probe;
    if (!parser.HandleNextDocument(probe)) return std::nullopt;
    if (probe.empty()) {
      if (last_empty_pos && *last_empty_pos == probe.first().pos) throw StuckParser{probe.first()};
      last_empty_pos = probe.first().pos;
      continue;
    }
    last_empty_pos.reset();
    if (!first) return probe.first();
    first = false;
  }
  throw StuckParser{YAML::Mark::null_mark()};
}

}  // namespace

YAML::Node parseYamlDocument(const std::string& text, const std::string& source) {
  const auto syntaxError = [&](const YAML::Mark& mark, const std::string& rule) {
    return ConfigError({Diagnostic{source, mark.line + 1, mark.column + 1, "", "", rule}});
  };
  try {
    if (const auto second = secondDocument(text)) {
      throw syntaxError(*second, "a second YAML document ('---'): the file must hold one");
    }
    YAML::Node root = YAML::Load(text);
    std::vector<Diagnostic> duplicates;
    reportDuplicateKeys(root, "", source, duplicates);
    if (!duplicates.empty()) throw ConfigError(std::move(duplicates));
    return root;
  } catch (const StuckParser& e) {
    throw syntaxError(e.mark, "YAML syntax error: unexpected text here");
  } catch (const YAML::ParserException& e) {
    throw syntaxError(e.mark, "YAML syntax error: " + e.msg);
  }
}

}  // namespace surfscout
