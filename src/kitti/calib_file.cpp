#include "src/kitti/calib_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "src/io/file_bytes.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/text_fields.h"

namespace zdepth::kitti {
namespace {

// One decimal floating-point token, fully consumed, finite.
bool ParseNumber(const std::string& token, double* value) {
  const char* begin = token.data();
  const char* end = token.data() + token.size();
  // from_chars takes no '+' sign; accept one, but not "+-1" or "++1".
  if (begin != end && *begin == '+') {
    ++begin;
    if (begin != end && (*begin == '+' || *begin == '-')) return false;
  }
  if (begin == end) return false;
  const auto [ptr, ec] = std::from_chars(begin, end, *value, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

}  // namespace

CalibrationFile CalibrationFile::Read(const std::string& path) {
  return Parse(ReadFileBytes(path, "calibration", std::size_t{1} << 24), path);
}

CalibrationFile CalibrationFile::Parse(const std::string& text, const std::string& name) {
  CalibrationFile file(name);
  const std::vector<std::string> lines = SplitLines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int line_number = static_cast<int>(i) + 1;
    if (Trim(line).empty()) continue;
    const std::string where = "calibration '" + name + "' line " + std::to_string(line_number) + ": ";
    if (line.find('\0') != std::string::npos) throw InputError(where + "contains a NUL byte");
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) throw InputError(where + "no ':' in '" + Printable(line, 60) + "'");
    const std::string key = Trim(line.substr(0, colon));
    if (key.empty()) throw InputError(where + "empty key");
    if (const Entry* old = file.Find(key)) {
      throw InputError(where + "key '" + Printable(key, 60) + "' repeats line " + std::to_string(old->line));
    }
    file.index_.emplace(key, file.entries_.size());
    file.entries_.push_back({key, Trim(line.substr(colon + 1)), line_number});
  }
  return file;
}

const CalibrationFile::Entry* CalibrationFile::Find(const std::string& key) const {
  const auto it = index_.find(key);
  return it == index_.end() ? nullptr : &entries_[it->second];
}

bool CalibrationFile::Has(const std::string& key) const { return Find(key) != nullptr; }

void CalibrationFile::Fail(const std::string& key, const std::string& why) const {
  const Entry* e = Find(key);
  const std::string line = e && e->line > 0 ? " (line " + std::to_string(e->line) + ")" : "";
  throw InputError("calibration '" + name_ + "': key '" + key + "'" + line + ": " + why);
}

const std::string& CalibrationFile::Text(const std::string& key) const {
  const Entry* e = Find(key);
  if (!e) Fail(key, "missing");
  return e->value;
}

std::vector<double> CalibrationFile::Numbers(const std::string& key) const {
  std::vector<double> numbers;
  for (const std::string& token : SplitFields(Text(key))) {
    double v = 0.0;
    if (!ParseNumber(token, &v)) {
      Fail(key, "malformed number '" + Printable(token, 60) + "' (value " + std::to_string(numbers.size() + 1) + ")");
    }
    numbers.push_back(v);
  }
  return numbers;
}

double CalibrationFile::Number(const std::string& key) const { return Matrix(key, 1, 1)(0, 0); }

Eigen::MatrixXd CalibrationFile::Matrix(const std::string& key, int rows, int cols) const {
  const std::vector<double> v = Numbers(key);
  if (v.size() != static_cast<std::size_t>(rows) * cols) {
    Fail(key, "expected " + std::to_string(rows * cols) + " numbers (" + std::to_string(rows) + "x" +
                  std::to_string(cols) + "), found " + std::to_string(v.size()));
  }
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) m(r, c) = v[static_cast<std::size_t>(r) * cols + c];
  }
  return m;
}

void CalibrationFile::Set(const std::string& key, const std::string& value) {
  const auto it = index_.find(key);
  if (it != index_.end()) {
    entries_[it->second].value = value;
    return;
  }
  index_.emplace(key, entries_.size());
  entries_.push_back({key, value, 0});
}

std::string CalibrationFile::ToText() const {
  std::string text;
  for (const Entry& e : entries_) text += e.key + ": " + e.value + "\n";
  return text;
}

void CalibrationFile::Write(const std::string& path) const {
  for (const Entry& e : entries_) {
    if (e.key.empty() || e.key.find_first_of(":\n") != std::string::npos ||
        e.value.find('\n') != std::string::npos) {
      throw std::invalid_argument("calibration '" + path + "': key '" + e.key + "' cannot be written");
    }
  }
  WriteFileBytes(path, "calibration", ToText());
}

std::string FormatNumbers(const double* values, int count, int digits) {
  if (digits < 0 || digits > 17) throw std::invalid_argument("FormatNumbers: digits must be in [0, 17]");
  std::string out;
  char buffer[64];
  for (int i = 0; i < count; ++i) {
    std::snprintf(buffer, sizeof buffer, "%.*e", digits, values[i]);
    if (i > 0) out += ' ';
    out += buffer;
  }
  return out;
}

}  // namespace zdepth::kitti
