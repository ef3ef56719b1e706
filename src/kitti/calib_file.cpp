#include "src/kitti/calib_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "src/io/stereo_pair.h"
#include "src/io/file_bytes.h"

namespace zdepth::kitti {
namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && IsBlank(s[b])) ++b;
  while (e > b && IsBlank(s[e - 1])) --e;
  return s.substr(b, e - b);
}

std::string Printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s.substr(0, 60)) out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  return s.size() > 60 ? out + "..." : out;
}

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
  std::size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    const std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (Trim(line).empty()) continue;
    const std::string where = "calibration '" + name + "' line " + std::to_string(line_number) + ": ";
    if (line.find('\0') != std::string::npos) throw InputError(where + "contains a NUL byte");
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) throw InputError(where + "no ':' in '" + Printable(line) + "'");
    const std::string key = Trim(line.substr(0, colon));
    if (key.empty()) throw InputError(where + "empty key");
    if (const Entry* old = file.Find(key)) {
      throw InputError(where + "key '" + Printable(key) + "' repeats line " + std::to_string(old->line));
    }
    file.entries_.push_back({key, Trim(line.substr(colon + 1)), line_number});
  }
  return file;
}

const CalibrationFile::Entry* CalibrationFile::Find(const std::string& key) const {
  for (const Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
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
  const std::string& value = Text(key);
  std::vector<double> numbers;
  std::size_t i = 0;
  while (i < value.size()) {
    while (i < value.size() && IsBlank(value[i])) ++i;
    std::size_t j = i;
    while (j < value.size() && !IsBlank(value[j])) ++j;
    if (j == i) break;
    const std::string token = value.substr(i, j - i);
    double v = 0.0;
    if (!ParseNumber(token, &v)) {
      Fail(key, "malformed number '" + Printable(token) + "' (value " + std::to_string(numbers.size() + 1) + ")");
    }
    numbers.push_back(v);
    i = j;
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
  for (Entry& e : entries_) {
    if (e.key == key) {
      e.value = value;
      return;
    }
  }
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
