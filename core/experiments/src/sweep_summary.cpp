#include "surfscout/experiments/sweep_summary.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>

#include "surfscout/sim/mission.hpp"

namespace surfscout {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// results.csv leads with the figures a reader looks for first.
const std::vector<std::string>& keyMetrics() {
  static const std::vector<std::string> keys{
      "completion_time_s", "path_length_m", "surface_coverage", "observable_coverage",
      "avg_confidence",    "collisions",    "terminated_by"};
  return keys;
}

struct MetricColumn {
  std::string name;   // paperMetricNames()
  std::string title;  // row title in the Markdown table
  int decimals;
};

const std::vector<MetricColumn>& summaryColumns() {
  static const std::vector<MetricColumn> columns{
      {"completion_time_min", "completion time (min)", 2},
      {"path_length_m", "path length (m)", 1},
      {"coverage_pct", "coverage (%)", 2},
      {"avg_confidence", "avg. confidence", 3}};
  return columns;
}

/// A run's value of a summary metric, from its metrics.json names.
std::optional<double> summaryValue(const RunRecord& record, const std::string& metric) {
  auto get = [&](const std::string& key) -> std::optional<double> {
    const auto it = record.numbers.find(key);
    if (it == record.numbers.end()) return std::nullopt;
    return it->second;
  };
  if (metric == "completion_time_min") {
    const auto s = get("completion_time_s");
    return s ? std::optional(*s / 60.0) : std::nullopt;
  }
  if (metric == "coverage_pct") {
    const auto c = get("surface_coverage");
    return c ? std::optional(100.0 * *c) : std::nullopt;
  }
  return get(metric);
}

void flatten(const json& j, const std::string& key, RunRecord& record) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) flatten(v, key.empty() ? k : key + "." + k, record);
  } else if (j.is_array()) {
    // Lists of numbers are per-run figures (a histogram, a box corner); lists
    // of objects are time series, which a one-row-per-run table cannot hold.
    if (std::any_of(j.begin(), j.end(), [](const json& e) { return e.is_structured(); })) return;
    for (std::size_t i = 0; i < j.size(); ++i) flatten(j[i], key + "." + std::to_string(i), record);
  } else if (j.is_number()) {
    record.numbers[key] = j.get<double>();
  } else if (j.is_boolean()) {
    record.numbers[key] = j.get<bool>() ? 1.0 : 0.0;
  } else if (j.is_string()) {
    record.texts[key] = j.get<std::string>();
  }
}

/// Shortest text that reads back as the same double.
std::string formatNumber(double value) {
  if (std::isnan(value)) return "";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string formatFixed(double value, int decimals) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

/// RFC 4180: fields with separators, quotes or line breaks are quoted.
std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csvRow(const std::vector<std::string>& fields) {
  std::string row;
  for (std::size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + csvField(fields[i]);
  return row + "\n";
}

const SweepAxisEntry& entry(const std::vector<SweepAxisEntry>& entries, const std::string& name) {
  for (const auto& e : entries) {
    if (e.name == name) return e;
  }
  throw SweepError("the sweep plan lists no '" + name + "'");
}

std::optional<double> paperValue(const Sweep& sweep, const CellSummary& cell,
                                 const std::string& metric) {
  const auto scene = sweep.paper.find(cell.scene);
  if (scene == sweep.paper.end()) return std::nullopt;
  const auto planner = scene->second.find(cell.planner);
  if (planner == scene->second.end()) return std::nullopt;
  const auto value = planner->second.find(metric);
  if (value == planner->second.end()) return std::nullopt;
  return value->second;
}

std::string stoppedBy(const CellSummary& cell, const std::string& separator) {
  std::string out;
  for (const auto& [reason, count] : cell.terminated_by) {
    out += (out.empty() ? "" : separator) + reason + " " + std::to_string(count);
  }
  return out;
}

}  // namespace

std::vector<RunRecord> collectRunRecords(const Sweep& sweep, const fs::path& out_dir) {
  std::vector<RunRecord> records;
  for (const SweepRun& run : sweep.runs) {
    RunRecord record;
    record.run = run;
    record.state = inspectRun(out_dir, run);
    if (record.state == RunState::kFinished) {
      std::ifstream in(finalRunDir(out_dir, run) / "metrics.json");
      flatten(json::parse(in), "", record);
    }
    records.push_back(std::move(record));
  }
  return records;
}

MeanStd meanStd(const std::vector<double>& values) {
  MeanStd out;
  out.n = values.size();
  if (values.empty()) return MeanStd{kNaN, kNaN, 0};
  const double n = static_cast<double>(values.size());
  out.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  if (values.size() < 2) {
    out.std = kNaN;
    return out;
  }
  double squares = 0;
  for (const double v : values) squares += (v - out.mean) * (v - out.mean);
  out.std = std::sqrt(squares / (n - 1));
  return out;
}

std::vector<CellSummary> summarizeRuns(const std::vector<RunRecord>& records) {
  std::vector<CellSummary> cells;
  std::map<std::tuple<std::string, std::string, std::string>, std::size_t> index;
  std::vector<std::map<std::string, std::vector<double>>> values;
  for (const RunRecord& record : records) {
    const auto key = std::make_tuple(record.run.scene, record.run.planner, record.run.variant);
    auto [it, inserted] = index.emplace(key, cells.size());
    if (inserted) {
      CellSummary cell;
      cell.scene = record.run.scene;
      cell.planner = record.run.planner;
      cell.variant = record.run.variant;
      cells.push_back(std::move(cell));
      values.emplace_back();
    }
    CellSummary& cell = cells[it->second];
    ++cell.runs;
    if (record.state != RunState::kFinished) continue;
    ++cell.finished;
    for (const auto& metric : paperMetricNames()) {
      if (const auto v = summaryValue(record, metric)) values[it->second][metric].push_back(*v);
    }
    if (const auto c = record.numbers.find("collisions"); c != record.numbers.end()) {
      cell.collisions_total += c->second;
    }
    if (const auto t = record.texts.find("terminated_by"); t != record.texts.end()) {
      ++cell.terminated_by[t->second];
    }
  }
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (const auto& metric : paperMetricNames())
      cells[i].metrics[metric] = meanStd(values[i][metric]);
  }
  return cells;
}

std::string resultsCsv(const std::vector<RunRecord>& records) {
  std::set<std::string> all;
  for (const RunRecord& r : records) {
    for (const auto& [k, v] : r.numbers) all.insert(k);
    for (const auto& [k, v] : r.texts) all.insert(k);
  }
  std::vector<std::string> metrics;
  for (const auto& k : keyMetrics()) {
    if (all.erase(k)) metrics.push_back(k);
  }
  metrics.insert(metrics.end(), all.begin(), all.end());
  std::vector<std::string> header{"sweep.index", "sweep.scene", "sweep.planner", "sweep.variant",
                                  "sweep.seed",  "sweep.dir",   "status"};
  header.insert(header.end(), metrics.begin(), metrics.end());
  std::string out = csvRow(header);
  for (const RunRecord& r : records) {
    std::vector<std::string> row{
        std::to_string(r.run.index), r.run.scene,        r.run.planner,    r.run.variant,
        std::to_string(r.run.seed),  r.run.dir.string(), toString(r.state)};
    for (const auto& k : metrics) {
      if (const auto n = r.numbers.find(k); n != r.numbers.end()) {
        row.push_back(formatNumber(n->second));
      } else if (const auto t = r.texts.find(k); t != r.texts.end()) {
        row.push_back(t->second);
      } else {
        row.emplace_back();
      }
    }
    out += csvRow(row);
  }
  return out;
}

std::string summaryMarkdown(const Sweep& sweep, const std::vector<CellSummary>& cells) {
  std::size_t runs = 0, finished = 0;
  for (const auto& c : cells) {
    runs += c.runs;
    finished += c.finished;
  }
  std::ostringstream out;
  out << "# Sweep " << sweep.name << "\n\n"
      << finished << " of " << runs
      << " runs finished. Each cell: mean ± standard deviation over its finished runs";
  if (!sweep.paper.empty()) {
    out << "; in parentheses the paper's value"
        << (sweep.paper_source.empty() ? "" : " (" + sweep.paper_source + ")");
  }
  out << ".\n\n|";
  for (const auto& c : cells) {
    out << " | " << entry(sweep.scenes, c.scene).label << " "
        << entry(sweep.planners, c.planner).label;
    if (!c.variant.empty()) out << " / " << c.variant;
  }
  out << " |\n|---";
  for (std::size_t i = 0; i < cells.size(); ++i) out << "|---";
  out << "|\n";
  for (const MetricColumn& column : summaryColumns()) {
    out << "| " << column.title;
    for (const auto& c : cells) {
      const MeanStd& m = c.metrics.at(column.name);
      out << " | ";
      if (m.n == 0) {
        out << "–";
      } else {
        out << formatFixed(m.mean, column.decimals);
        if (m.n > 1) out << " ± " << formatFixed(m.std, column.decimals);
      }
      if (const auto paper = paperValue(sweep, c, column.name)) {
        out << " (" << formatNumber(*paper) << ")";
      }
    }
    out << " |\n";
  }
  out << "| collisions (total)";
  for (const auto& c : cells) out << " | " << (c.finished ? formatNumber(c.collisions_total) : "–");
  out << " |\n| runs finished";
  for (const auto& c : cells) out << " | " << c.finished << "/" << c.runs;
  out << " |\n| stopped by";
  for (const auto& c : cells) {
    const std::string reasons = stoppedBy(c, ", ");
    out << " | " << (reasons.empty() ? "–" : reasons);
  }
  out << " |\n";
  if (!sweep.notes.empty()) {
    out << "\n";
    for (const auto& note : sweep.notes) out << "- " << note << "\n";
  }
  return out.str();
}

std::string summaryCsv(const Sweep& sweep, const std::vector<CellSummary>& cells) {
  std::vector<std::string> header{"scene", "planner", "variant", "runs", "finished"};
  for (const auto& metric : paperMetricNames()) {
    header.push_back(metric + "_mean");
    header.push_back(metric + "_std");
  }
  header.push_back("collisions_total");
  header.push_back("stopped_by");
  for (const auto& metric : paperMetricNames()) header.push_back("paper_" + metric);
  std::string out = csvRow(header);
  for (const auto& c : cells) {
    std::vector<std::string> row{c.scene, c.planner, c.variant, std::to_string(c.runs),
                                 std::to_string(c.finished)};
    for (const auto& metric : paperMetricNames()) {
      row.push_back(formatNumber(c.metrics.at(metric).mean));
      row.push_back(formatNumber(c.metrics.at(metric).std));
    }
    row.push_back(formatNumber(c.collisions_total));
    row.push_back(stoppedBy(c, "; "));
    for (const auto& metric : paperMetricNames()) {
      const auto paper = paperValue(sweep, c, metric);
      row.push_back(paper ? formatNumber(*paper) : "");
    }
    out += csvRow(row);
  }
  return out;
}

std::string writeSweepSummary(const Sweep& sweep, const fs::path& out_dir) {
  const auto records = collectRunRecords(sweep, out_dir);
  const auto cells = summarizeRuns(records);
  const std::string markdown = summaryMarkdown(sweep, cells);
  writeFileAtomically(out_dir / "results.csv", resultsCsv(records));
  writeFileAtomically(out_dir / "summary.md", markdown);
  writeFileAtomically(out_dir / "summary.csv", summaryCsv(sweep, cells));
  return markdown;
}

}  // namespace surfscout
