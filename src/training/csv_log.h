#ifndef ZDEPTH_SRC_TRAINING_CSV_LOG_H_
#define ZDEPTH_SRC_TRAINING_CSV_LOG_H_

// A run's numeric log (log.csv, val.csv): a header of column names, then one row per logged
// step, first column "step". Each row is flushed as it is written, so a killed run keeps
// every row it logged. Resuming from a checkpoint at step s keeps the rows with step <= s and
// drops the later ones (logged after that checkpoint by the killed run, and about to be
// computed again), so the log of a resumed run is the log of an uninterrupted one.

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace zdepth {

class CsvLog {
 public:
  // columns[0] must be "step". resume: keep rows of an existing file with step <= keep_until
  // (its header must equal columns); else start a new file.
  // Throws std::runtime_error naming the file if it cannot be read or written or its header differs.
  CsvLog(const std::string& path, const std::vector<std::string>& columns, bool resume, std::int64_t keep_until);

  // values.size() == columns.size(); values[0] is the step. NaN is written as an empty cell.
  void Append(const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  // The values of one column over all rows (NaN for empty cells).
  std::vector<double> Column(const std::string& name) const;

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::ofstream out_;
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_TRAINING_CSV_LOG_H_
