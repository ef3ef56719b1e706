#include "src/training/csv_log.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace zdepth {

namespace {

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::string Join(const std::vector<std::string>& cells) {
  std::string s;
  for (std::size_t i = 0; i < cells.size(); ++i) s += (i ? "," : "") + cells[i];
  return s;
}

std::string Cell(double v) {
  if (std::isnan(v)) return "";
  char text[40];
  std::snprintf(text, sizeof(text), "%.9g", v);
  return text;
}

}  // namespace

CsvLog::CsvLog(const std::string& path, const std::vector<std::string>& columns, bool resume, std::int64_t keep_until)
    : path_(path), columns_(columns) {
  if (columns_.empty() || columns_[0] != "step") throw std::invalid_argument("CsvLog: the first column must be 'step'");
  if (resume) {
    std::ifstream in(path);
    std::string line;
    if (in && std::getline(in, line)) {
      if (line != Join(columns_))
        throw std::runtime_error("log '" + path + "' has columns '" + line + "', expected '" + Join(columns_) + "'");
      while (std::getline(in, line)) {
        const std::vector<std::string> cells = SplitCommas(line);
        if (cells.size() != columns_.size()) break;  // a row cut short by a kill: dropped
        std::vector<double> row;
        for (const std::string& c : cells) row.push_back(c.empty() ? NAN : std::strtod(c.c_str(), nullptr));
        if (row[0] > static_cast<double>(keep_until)) break;
        rows_.push_back(row);
      }
    }
  }
  out_.open(path, std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write log '" + path + "'");
  out_ << Join(columns_) << "\n";
  for (const auto& row : rows_) {
    std::vector<std::string> cells;
    for (double v : row) cells.push_back(Cell(v));
    out_ << Join(cells) << "\n";
  }
  out_.flush();
}

void CsvLog::Append(const std::vector<double>& values) {
  if (values.size() != columns_.size())
    throw std::invalid_argument("CsvLog '" + path_ + "': " + std::to_string(values.size()) + " values for " +
                                std::to_string(columns_.size()) + " columns");
  std::vector<std::string> cells;
  for (double v : values) cells.push_back(Cell(v));
  out_ << Join(cells) << "\n";
  out_.flush();
  if (!out_) throw std::runtime_error("writing log '" + path_ + "' failed");
  rows_.push_back(values);
}

std::vector<double> CsvLog::Column(const std::string& name) const {
  std::size_t k = 0;
  while (k < columns_.size() && columns_[k] != name) ++k;
  if (k == columns_.size()) throw std::invalid_argument("CsvLog '" + path_ + "': no column '" + name + "'");
  std::vector<double> values;
  for (const auto& row : rows_) values.push_back(row[k]);
  return values;
}

}  // namespace zdepth
