#ifndef ZDEPTH_EXPERIMENTS_STUDY_STUDY_FILES_H_
#define ZDEPTH_EXPERIMENTS_STUDY_STUDY_FILES_H_

// What the study's stages write, read back for its report (report_main.cpp):
//   experiments/study/runs.txt               name loss world seed, one run a line
//   <study>/runs/<run>/log.csv               train's log (step, ..., images_per_s, ...)
//   <study>/runs/<run>/val.csv               train's validation rows (step, ..., abs_rel, d1_all)
//   <study>/runs/<run>/provenance.tsv        train_runs.sh: commit, CPU, ... per piece
//   <study>/runs/<run>/wall_seconds          train_runs.sh: seconds [and start] per timed piece
//   <study>/eval/<run>/<protocol>/per_image.csv   evaluate_kitti: one row per test image

#include <map>
#include <string>
#include <vector>

namespace zdepth {

struct StudyRun {
  std::string name, loss, world;
  int seed = 0;
};

// Throws InputError naming the file for a missing file or a malformed line.
std::vector<StudyRun> ReadRuns(const std::string& path);

// A flag's comma-separated list ("a,b,,c" -> a, b, c: empty items dropped).
std::vector<std::string> SplitCommaList(const std::string& text);

// A CSV file with a header row; cells as text.
struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // The column's index; -1 if there is none.
  int Column(const std::string& name) const;
  // The cell as a number; NaN if empty or not a number.
  double Number(int row, int column) const;
};
// Tab-separated with separator '\t'. Throws InputError if the file cannot be read.
CsvTable ReadCsv(const std::string& path, char separator = ',');

// One value per test image of an evaluation: name -> per_image.csv's `column`. Empty if
// the evaluation does not exist; throws InputError if it has no such column.
std::map<std::string, double> PerImage(const std::string& study_dir, const std::string& run,
                                       const std::string& protocol, const std::string& column);

// The validation curve of a run: (step, value of `column`) per val.csv row with a finite
// value; empty without val.csv.
std::vector<std::pair<long, double>> ValidationCurve(const std::string& run_dir, const std::string& column);

// What a run's files say of how it was trained (not src/training/run_state.h's RunRecord,
// the checkpoint's record of a run's options).
struct RunHistory {
  bool started = false, done = false;
  long last_step = 0;
  double median_step_seconds = 0.0;  // NaN without logged steps
  // A piece is one (resumed) train process: a provenance.tsv row. A piece is timed when
  // wall_seconds has its line; a piece a kill ended before train_runs.sh could time it is not,
  // and then wall_seconds is a lower bound of the run's wall time.
  double wall_seconds = 0.0;  // of the timed pieces
  int pieces = 0, timed_pieces = 0;
  std::vector<std::string> commits;  // in order, without repeats
  std::vector<std::string> cpus;
  // train_runs.sh's hash of the train program per piece (in order, without repeats): the same
  // hash, the same code, whatever the commit.
  std::vector<std::string> binaries;
  int changed_source_files = 0;      // the largest count of any piece
};

// "model name (family F)" of /proc/cpuinfo's first processor; "unknown" where it has none.
std::string CpuDescription();

// batch: images per step (the median step is batch / images_per_s over the logged rows
// after step 1).
RunHistory ReadRunHistory(const std::string& run_dir, int batch);

}  // namespace zdepth

#endif  // ZDEPTH_EXPERIMENTS_STUDY_STUDY_FILES_H_
