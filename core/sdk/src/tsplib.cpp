#include "surfscout/sdk/tsplib.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "surfscout/sdk/files.hpp"
#include "surfscout/sdk/format.hpp"
#include "surfscout/sdk/memory_budget.hpp"
#include "surfscout/sdk/tour.hpp"

namespace surfscout {
namespace {

// 20000 nodes: a 3.2 GB distance matrix, already more than a laptop spares;
// the memory budget may refuse fewer.
constexpr long long kMaxDimension = 20000;
// An explicit 20000-node matrix in text is about 1.5 GB; its upper triangle fits.
constexpr std::size_t kMaxInstanceBytes = std::size_t{1} << 30;

/// Optima reported by Fischetti, Salazar González & Toth (1997) for the
/// GTSP-LIB instances the project benchmarks against (../shared/gtsplib).
const std::map<std::string, double>& reportedOptima() {
  static const std::map<std::string, double> kOptima = {{"39rat195", 854}, {"107si535", 13502}};
  return kOptima;
}

std::string trim(const std::string& text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(" \t\r") - first + 1);
}

/// Line-based for the specification part, token-based (across lines) for the
/// data sections, with line numbers for every error.
class TsplibParser {
 public:
  explicit TsplibParser(std::filesystem::path file) : file_(std::move(file)) {
    std::error_code error;
    if (std::filesystem::is_directory(file_, error)) {
      throw TsplibError(file_.string() + ": is a folder, not an instance file");
    }
    std::string text;
    try {
      text = readFileLimited(file_, kMaxInstanceBytes, "TSPLIB/GTSP-LIB instance", kMaxStreamBytes);
    } catch (const FileReadError& e) {
      throw TsplibError(e.what());
    }
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines_.push_back(line);
  }

  TsplibInstance parse() {
    while (row_ < lines_.size()) {
      const int line_no = static_cast<int>(row_) + 1;
      const std::string line = trim(lines_[row_++]);
      col_ = 0;
      if (line.empty()) continue;
      const auto key_end = line.find_first_of(": \t");
      const std::string key = line.substr(0, key_end);
      std::string value;
      if (key_end != std::string::npos) {
        value = trim(line.substr(key_end));
        if (!value.empty() && value.front() == ':') value = trim(value.substr(1));
      }
      if (key == "EOF") break;
      if (key.size() > 8 && key.compare(key.size() - 8, 8, "_SECTION") == 0) {
        if (!value.empty()) fail(line_no, "unexpected text after " + key + ": '" + value + "'");
        section(key, line_no);
      } else {
        header(key, value, line_no);
      }
    }
    return finish();
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw TsplibError(file_.string() + ":" + std::to_string(line) + ": " + message);
  }

  int lastLine() const { return static_cast<int>(std::max<std::size_t>(lines_.size(), 1)); }

  void header(const std::string& key, const std::string& value, int line) {
    if (key == "COMMENT" || key == "DISPLAY_DATA_TYPE") return;  // informative only
    if (!seen_.emplace(key, line).second) {
      fail(line, key + " given twice (first on line " + std::to_string(seen_[key]) + ")");
    }
    if (key == "NAME") {
      name_ = value;
    } else if (key == "TYPE") {
      // GTSP-LIB files as distributed (GLNS.jl's among them) say "TSP" or
      // "AGTSP" with a comment; GTSP_SETS is what makes an instance a GTSP.
      type_ = value.substr(0, value.find_first_of(" \t("));
      if (type_ != "TSP" && type_ != "GTSP" && type_ != "AGTSP") {
        fail(line, "TYPE " + value + " is not supported (TSP, GTSP or AGTSP)");
      }
    } else if (key == "DIMENSION") {
      dimension_ = positive(value, key, line);
      // An explicit instance is held as read, and a solver caches its costs.
      const double n = dimension_;
      requireWithinMemoryBudget(
          2 * sizeof(double) * n * n,
          file_.string() + ":" + std::to_string(line) + ": DIMENSION " + value,
          "two " + value + " x " + value + " matrices of doubles (the file's, a solver's)",
          "use a smaller instance or set a larger budget");
    } else if (key == "GTSP_SETS") {
      num_sets_ = positive(value, key, line);
    } else if (key == "EDGE_WEIGHT_TYPE") {
      if (value != "EUC_2D" && value != "EXPLICIT") {
        fail(line, "EDGE_WEIGHT_TYPE " + value + " is not supported (EUC_2D or EXPLICIT)");
      }
      weight_type_ = value;
    } else if (key == "EDGE_WEIGHT_FORMAT") {
      static const std::vector<std::string> kFormats = {
          "FUNCTION", "FULL_MATRIX", "UPPER_ROW", "LOWER_ROW", "UPPER_DIAG_ROW", "LOWER_DIAG_ROW"};
      if (std::find(kFormats.begin(), kFormats.end(), value) == kFormats.end()) {
        fail(line, "EDGE_WEIGHT_FORMAT " + value +
                       " is not supported (FULL_MATRIX, UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW, "
                       "LOWER_DIAG_ROW or FUNCTION)");
      }
      weight_format_ = value;
    } else if (key == "NODE_COORD_TYPE") {
      if (value != "TWOD_COORDS" && value != "NO_COORDS") {
        fail(line, "NODE_COORD_TYPE " + value + " is not supported (TWOD_COORDS or NO_COORDS)");
      }
    } else if (key == "OPTIMUM" || key == "BEST_KNOWN") {
      double optimum = 0;
      if (!parseNumber(value, optimum) || optimum < 0) {
        fail(line, key + " = '" + value + "' is not a number >= 0");
      }
      optimum_ = optimum;
    } else {
      fail(line, "unknown keyword '" + key + "'");
    }
  }

  int positive(const std::string& value, const std::string& key, int line) const {
    long long number = 0;
    if (!parseInteger(value, number) || number < 1 || number > kMaxDimension) {
      fail(line, key + " = '" + value + "': expected an integer in [1, " +
                     std::to_string(kMaxDimension) +
                     "] (the solvers hold a full distance matrix of DIMENSION^2 doubles)");
    }
    return static_cast<int>(number);
  }

  static bool parseNumber(const std::string& text, double& out) {
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
    return error == std::errc() && end == text.data() + text.size() && std::isfinite(out);
  }

  static bool parseInteger(const std::string& text, long long& out) {
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
    return error == std::errc() && end == text.data() + text.size();
  }

  /// The next whitespace-separated token of a data section; `line` is its line.
  std::string token(const std::string& section, const std::string& expected, int& line) {
    while (row_ <= lines_.size()) {
      const std::string& text = lines_[row_ - 1];
      const auto first = text.find_first_not_of(" \t\r", col_);
      if (first != std::string::npos) {
        const auto last = text.find_first_of(" \t\r", first);
        col_ = last == std::string::npos ? text.size() : last;
        line = static_cast<int>(row_);
        return text.substr(first, col_ - first);
      }
      if (row_ == lines_.size()) break;
      ++row_;
      col_ = 0;
    }
    fail(lastLine(), section + " ends before " + expected);
  }

  double number(const std::string& section, const std::string& expected, int& line) {
    const std::string text = token(section, expected, line);
    double value = 0;
    if (!parseNumber(text, value)) {
      fail(line, "'" + text + "' in " + section + " is not a number (expected " + expected + ")");
    }
    return value;
  }

  int id(const std::string& section, const std::string& expected, int max, int& line) {
    const std::string text = token(section, expected, line);
    long long value = 0;
    if (!parseInteger(text, value) || value < 1 || value > max) {
      if (value == -1 && text == "-1") return -1;
      fail(line, "'" + text + "' in " + section + " is not " + expected + " in [1, " +
                     std::to_string(max) + "]");
    }
    return static_cast<int>(value);
  }

  int requireDimension(const std::string& section, int line) const {
    if (dimension_ == 0) fail(line, section + " before DIMENSION");
    return dimension_;
  }

  void section(const std::string& key, int line) {
    if (!seen_.emplace(key, line).second) {
      fail(line, key + " given twice (first on line " + std::to_string(seen_[key]) + ")");
    }
    // Data starts on the line after the keyword.
    ++row_;
    col_ = 0;
    if (key == "NODE_COORD_SECTION" || key == "DISPLAY_DATA_SECTION") {
      const int n = requireDimension(key, line);
      std::vector<double> coords(2 * static_cast<std::size_t>(n));
      std::vector<bool> given(n, false);
      for (int k = 0; k < n; ++k) {
        int at = line;
        const std::string expected =
            "node " + std::to_string(k + 1) + " of " + std::to_string(n) + ": id x y";
        const int node = id(key, "a node id", n, at);
        if (node < 0) fail(at, "-1 in " + key + " is not a node id");
        if (given[node - 1]) fail(at, "node " + std::to_string(node) + " given twice in " + key);
        given[node - 1] = true;
        coords[2 * (node - 1)] = number(key, expected, at);
        coords[2 * (node - 1) + 1] = number(key, expected, at);
      }
      if (key == "NODE_COORD_SECTION") coords_ = std::move(coords);
    } else if (key == "EDGE_WEIGHT_SECTION") {
      edgeWeights(requireDimension(key, line), line);
    } else if (key == "GTSP_SET_SECTION") {
      const int n = requireDimension(key, line);
      if (num_sets_ == 0) fail(line, key + " before GTSP_SETS");
      sets_.assign(num_sets_, {});
      std::vector<bool> given(num_sets_, false);
      for (int k = 0; k < num_sets_; ++k) {
        int at = line;
        const int set = id(key, "a set id", num_sets_, at);
        if (set < 0) fail(at, "-1 in " + key + " where a set id was expected");
        if (given[set - 1]) fail(at, "set " + std::to_string(set) + " given twice");
        given[set - 1] = true;
        const std::string expected = "a node id or the -1 that ends set " + std::to_string(set);
        for (int node = id(key, expected, n, at); node != -1; node = id(key, expected, n, at)) {
          sets_[set - 1].push_back(node - 1);
        }
      }
      sets_line_ = line;
    } else {
      fail(line, "unknown section '" + key + "'");
    }
    // The header loop resumes on the line after the last value read.
    const std::string& text = lines_[row_ - 1];
    if (text.find_first_not_of(" \t\r", col_) != std::string::npos) {
      fail(static_cast<int>(row_),
           "unexpected text after the " + key + " data: '" + trim(text.substr(col_)) + "'");
    }
  }

  void edgeWeights(int n, int line) {
    if (weight_format_.empty() || weight_format_ == "FUNCTION") {
      fail(line,
           "EDGE_WEIGHT_SECTION needs EDGE_WEIGHT_FORMAT (FULL_MATRIX, UPPER_ROW, "
           "LOWER_ROW, UPPER_DIAG_ROW or LOWER_DIAG_ROW) before it");
    }
    weights_.assign(static_cast<std::size_t>(n) * n, 0.0);
    const bool full = weight_format_ == "FULL_MATRIX";
    const bool upper = weight_format_.rfind("UPPER", 0) == 0;
    const bool diagonal = weight_format_.find("DIAG") != std::string::npos;
    for (int i = 0; i < n; ++i) {
      int first = 0;
      int last = n - 1;
      if (!full) {
        first = upper ? (diagonal ? i : i + 1) : 0;
        last = upper ? n - 1 : (diagonal ? i : i - 1);
      }
      for (int j = first; j <= last; ++j) {
        int at = line;
        const std::string expected = "the weight of row " + std::to_string(i + 1) + ", column " +
                                     std::to_string(j + 1) + " (" + weight_format_ + ")";
        const double weight = number("EDGE_WEIGHT_SECTION", expected, at);
        if (weight < 0) {
          fail(at, "weight " + std::to_string(weight) + " of row " + std::to_string(i + 1) +
                       ", column " + std::to_string(j + 1) + " is negative");
        }
        weights_[static_cast<std::size_t>(i) * n + j] = weight;
        if (!full) weights_[static_cast<std::size_t>(j) * n + i] = weight;
      }
    }
  }

  /// The solvers reverse tour segments, which is only right when every
  /// distance is the same both ways (an AGTSP instance may still be).
  void requireSymmetric(int n, int line) const {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double ij = weights_[static_cast<std::size_t>(i) * n + j];
        const double ji = weights_[static_cast<std::size_t>(j) * n + i];
        if (ij != ji) {
          fail(line, "the distance from node " + std::to_string(i + 1) + " to " +
                         std::to_string(j + 1) + " is " + formatNumber(ij) + " and back " +
                         formatNumber(ji) +
                         ": asymmetric instances are not supported (the tour solvers assume "
                         "symmetric distances)");
        }
      }
    }
  }

  TsplibInstance finish() {
    const int end = lastLine();
    if (dimension_ == 0) fail(end, "no DIMENSION");
    if (weight_type_.empty()) fail(end, "no EDGE_WEIGHT_TYPE");
    const int n = dimension_;
    if (weight_type_ == "EUC_2D") {
      if (coords_.empty()) fail(end, "no NODE_COORD_SECTION (EDGE_WEIGHT_TYPE EUC_2D needs one)");
    } else if (weights_.empty()) {
      fail(end, "no EDGE_WEIGHT_SECTION (EDGE_WEIGHT_TYPE EXPLICIT needs one)");
    }
    if (type_ != "TSP" && num_sets_ == 0) fail(end, "TYPE " + type_ + " without GTSP_SETS");
    if (num_sets_ > 0 && sets_.empty()) fail(end, "GTSP_SETS without a GTSP_SET_SECTION");

    TsplibInstance instance;
    instance.name = name_;
    instance.problem.num_nodes = n;
    if (weight_type_ == "EUC_2D") {
      // Computed when asked (TSPLIB's nint): n^2 weights would cost what the
      // solvers' own caches already hold.
      auto coords = std::make_shared<const std::vector<double>>(std::move(coords_));
      instance.problem.cost = [coords](int i, int j) {
        const double dx = (*coords)[2 * i] - (*coords)[2 * j];
        const double dy = (*coords)[2 * i + 1] - (*coords)[2 * j + 1];
        return std::floor(std::sqrt(dx * dx + dy * dy) + 0.5);  // TSPLIB 95's own formula
      };
    } else {
      requireSymmetric(n, end);
      auto weights = std::make_shared<const std::vector<double>>(std::move(weights_));
      instance.problem.cost = [weights, n](int i, int j) {
        return (*weights)[static_cast<std::size_t>(i) * n + j];
      };
    }
    instance.problem.clusters = sets_;
    instance.problem.closed = true;
    if (auto error = checkProblem(instance.problem, 1, "set")) fail(sets_line_, *error);
    instance.reported_optimum = optimum_;
    if (!optimum_) {
      const auto it = reportedOptima().find(name_);
      if (it != reportedOptima().end()) instance.reported_optimum = it->second;
    }
    return instance;
  }

  std::filesystem::path file_;
  std::vector<std::string> lines_;
  std::size_t row_ = 0;  // 1-based line of the data cursor inside sections
  std::size_t col_ = 0;
  std::map<std::string, int> seen_;
  std::string name_;
  std::string type_;
  std::string weight_type_;
  std::string weight_format_;
  int dimension_ = 0;
  int num_sets_ = 0;
  int sets_line_ = 0;
  std::vector<double> coords_;
  std::vector<double> weights_;
  std::vector<std::vector<int>> sets_;
  std::optional<double> optimum_;
};

}  // namespace

TsplibInstance readTsplib(const std::filesystem::path& file) { return TsplibParser(file).parse(); }

}  // namespace surfscout
