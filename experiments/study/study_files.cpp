#include "experiments/study/study_files.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "src/io/stereo_pair.h"

namespace zdepth {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitLine(const std::string& line, char separator) {
  std::vector<std::string> cells;
  std::string cell;
  std::stringstream s(line);
  while (std::getline(s, cell, separator)) cells.push_back(cell);
  if (!line.empty() && line.back() == separator) cells.emplace_back();
  return cells;
}

void AddOnce(std::vector<std::string>* list, const std::string& value) {
  if (std::find(list->begin(), list->end(), value) == list->end()) list->push_back(value);
}

}  // namespace

std::vector<std::string> SplitCommaList(const std::string& text) {
  std::vector<std::string> items;
  for (std::string& item : SplitLine(text, ','))
    if (!item.empty()) items.push_back(std::move(item));
  return items;
}

std::vector<StudyRun> ReadRuns(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path + "'");
  std::vector<StudyRun> runs;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    StudyRun r;
    if (!(fields >> r.name >> r.loss >> r.world >> r.seed)) throw InputError("'" + path + "': bad line '" + line + "'");
    runs.push_back(r);
  }
  return runs;
}

int CsvTable::Column(const std::string& name) const {
  const auto it = std::find(header.begin(), header.end(), name);
  return it == header.end() ? -1 : static_cast<int>(it - header.begin());
}

double CsvTable::Number(int row, int column) const {
  if (row < 0 || row >= static_cast<int>(rows.size()) || column < 0 ||
      column >= static_cast<int>(rows[row].size()))
    return std::nan("");
  const std::string& cell = rows[row][column];
  if (cell.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : std::nan("");
}

CsvTable ReadCsv(const std::string& path, char separator) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot read '" + path + "'");
  CsvTable t;
  std::string line;
  if (std::getline(in, line)) t.header = SplitLine(line, separator);
  while (std::getline(in, line))
    if (!line.empty()) t.rows.push_back(SplitLine(line, separator));
  return t;
}

std::map<std::string, double> PerImage(const std::string& study_dir, const std::string& run,
                                       const std::string& protocol, const std::string& column) {
  const std::string path = study_dir + "/eval/" + run + "/" + protocol + "/per_image.csv";
  std::map<std::string, double> values;
  if (!fs::exists(path)) return values;
  const CsvTable t = ReadCsv(path);
  const int name = t.Column("name"), c = t.Column(column);
  if (name < 0 || c < 0) throw InputError("'" + path + "' has no column 'name' or '" + column + "'");
  for (int r = 0; r < static_cast<int>(t.rows.size()); ++r) values[t.rows[r][name]] = t.Number(r, c);
  return values;
}

std::vector<std::pair<long, double>> ValidationCurve(const std::string& run_dir, const std::string& column) {
  std::vector<std::pair<long, double>> curve;
  const std::string path = run_dir + "/val.csv";
  if (!fs::exists(path)) return curve;
  const CsvTable t = ReadCsv(path);
  const int step = t.Column("step"), c = t.Column(column);
  if (step < 0 || c < 0) throw InputError("'" + path + "' has no column 'step' or '" + column + "'");
  for (int r = 0; r < static_cast<int>(t.rows.size()); ++r) {
    const double s = t.Number(r, step), v = t.Number(r, c);
    if (std::isfinite(s) && std::isfinite(v)) curve.emplace_back(static_cast<long>(s), v);
  }
  return curve;
}

std::string CpuDescription() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, name = "unknown", family;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0 && name == "unknown") name = line.substr(line.find(':') + 2);
    if (line.rfind("cpu family", 0) == 0 && family.empty()) family = line.substr(line.find(':') + 2);
  }
  return name + (family.empty() ? "" : " (family " + family + ")");
}

RunHistory ReadRunHistory(const std::string& run_dir, int batch) {
  RunHistory rec;
  rec.median_step_seconds = std::nan("");
  rec.done = fs::exists(run_dir + "/done");
  if (fs::exists(run_dir + "/log.csv")) {
    rec.started = true;
    const CsvTable log = ReadCsv(run_dir + "/log.csv");
    const int step = log.Column("step"), ips = log.Column("images_per_s");
    std::vector<double> seconds;
    for (int r = 0; r < static_cast<int>(log.rows.size()); ++r) {
      const double s = log.Number(r, step), v = log.Number(r, ips);
      if (!std::isfinite(s)) continue;
      rec.last_step = std::max(rec.last_step, static_cast<long>(s));
      if (s > 1 && v > 0.0) seconds.push_back(batch / v);
    }
    if (!seconds.empty()) {
      std::sort(seconds.begin(), seconds.end());
      rec.median_step_seconds = seconds[seconds.size() / 2];
    }
  }
  // A line per timed piece: its seconds, then (since the kill-timed pieces) its start.
  std::ifstream wall(run_dir + "/wall_seconds");
  std::string line;
  while (std::getline(wall, line)) {
    std::istringstream fields(line);
    double seconds;
    if (!(fields >> seconds)) continue;
    rec.wall_seconds += seconds;
    ++rec.timed_pieces;
  }
  if (fs::exists(run_dir + "/provenance.tsv")) {
    const CsvTable p = ReadCsv(run_dir + "/provenance.tsv", '\t');
    rec.pieces = static_cast<int>(p.rows.size());
    const int commit = p.Column("commit"), cpu = p.Column("cpu"), changed = p.Column("changed_source_files");
    const int binary = p.Column("train_sha256");  // absent in the provenance of early runs
    for (int r = 0; r < static_cast<int>(p.rows.size()); ++r) {
      if (commit >= 0 && commit < static_cast<int>(p.rows[r].size())) AddOnce(&rec.commits, p.rows[r][commit]);
      if (cpu >= 0 && cpu < static_cast<int>(p.rows[r].size())) AddOnce(&rec.cpus, p.rows[r][cpu]);
      if (binary >= 0 && binary < static_cast<int>(p.rows[r].size())) AddOnce(&rec.binaries, p.rows[r][binary]);
      const double n = p.Number(r, changed);
      if (std::isfinite(n)) rec.changed_source_files = std::max(rec.changed_source_files, static_cast<int>(n));
    }
  }
  return rec;
}

}  // namespace zdepth
