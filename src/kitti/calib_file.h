#ifndef ZDEPTH_SRC_KITTI_CALIB_FILE_H_
#define ZDEPTH_SRC_KITTI_CALIB_FILE_H_

// A KITTI calibration text file (calib_cam_to_cam.txt, calib_velo_to_cam.txt,
// calib_imu_to_velo.txt, the stereo benchmark's calib files): one "key: value" per line.
// Every key is kept with its value text; numeric values are parsed on request, so text
// values such as "calib_time: 09-Jan-2012 13:57:47" are kept as they are.
//
// Parsing rules: the key is the text before the first ':' (trimmed), the value the rest
// (trimmed); a trailing '\r' is dropped; blank lines are skipped. A non-blank line without
// ':' , an empty key or a key given twice is an error naming the file and the line.
// Numbers are whitespace-separated decimal floating-point tokens ("9.842439e+02", "-1",
// "+0.5"); anything else (also nan/inf) is a malformed number. The evaluation script
// (monodepth's read_calib_file) splits on single spaces only; this reader also accepts runs
// of spaces and tabs.

#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace zdepth::kitti {

class CalibrationFile {
 public:
  struct Entry {
    std::string key;
    std::string value;  // trimmed value text
    int line = 0;       // 1-based line in the file (0 if set in code)
  };

  CalibrationFile() = default;
  explicit CalibrationFile(std::string name) : name_(std::move(name)) {}

  // Throws InputError (src/io/stereo_pair.h) naming the file: missing/unreadable file,
  // and the parse errors above (with the line number).
  static CalibrationFile Read(const std::string& path);
  static CalibrationFile Parse(const std::string& text, const std::string& name);

  const std::string& name() const { return name_; }  // the path, for messages
  const std::vector<Entry>& entries() const { return entries_; }
  bool Has(const std::string& key) const;

  // Every accessor throws InputError "calibration '<file>': key '<key>': <reason>" for a
  // missing key, a malformed number or a wrong count.
  const std::string& Text(const std::string& key) const;
  std::vector<double> Numbers(const std::string& key) const;
  double Number(const std::string& key) const;  // exactly one number
  // rows x cols numbers, stored row by row as KITTI does.
  Eigen::MatrixXd Matrix(const std::string& key, int rows, int cols) const;

  // Appends or replaces (keeping the position) a key.
  void Set(const std::string& key, const std::string& value);
  // "key: value\n" per entry in order.
  std::string ToText() const;
  // Throws std::runtime_error naming the file if it cannot be written.
  void Write(const std::string& path) const;

 private:
  const Entry* Find(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& why) const;

  std::string name_;
  std::vector<Entry> entries_;
  std::unordered_map<std::string, std::size_t> index_;  // key -> position in entries_
};

// Formats numbers KITTI's way, printf "%.<digits>e" separated by single spaces
// (digits = 6 gives KITTI's own files, e.g. "7.215377e+02"; 16 round-trips a double).
std::string FormatNumbers(const double* values, int count, int digits);

}  // namespace zdepth::kitti

#endif  // ZDEPTH_SRC_KITTI_CALIB_FILE_H_
