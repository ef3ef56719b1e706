#ifndef ZDEPTH_TESTS_KITTI_TEST_FILES_H_
#define ZDEPTH_TESTS_KITTI_TEST_FILES_H_

// Fixtures for the KITTI reader tests: a per-test temporary folder, file writing, the
// message of an expected exception, and calibration text in KITTI's own format.

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <unistd.h>

namespace zdepth::testing {

class KittiTempDir {
 public:
  KittiTempDir() {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("zdepth_kitti_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path_);
  }
  ~KittiTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  KittiTempDir(const KittiTempDir&) = delete;
  KittiTempDir& operator=(const KittiTempDir&) = delete;

  std::string File(const std::string& name) const { return (path_ / name).string(); }
  std::string path() const { return path_.string(); }

  // Writes bytes to File(name) and returns its path.
  std::string Write(const std::string& name, const std::string& bytes) const {
    const std::string file = File(name);
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return file;
  }

 private:
  std::filesystem::path path_;
};

// The what() of the std::exception that f throws; fails the test if it throws none.
inline std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception was thrown";
  return "";
}

// Contains every key of KITTI's calib_cam_to_cam.txt, formatted as KITTI does. P_rect_02,
// P_rect_03, R_rect_00, S_rect_02 and the velodyne R, T below are the 2011_09_26 values;
// the other numbers are of KITTI's shape but not copied from a file (they only have to parse).
inline std::string KittiCamToCamText() {
  std::string t = "calib_time: 09-Jan-2012 13:57:47\ncorner_dist: 9.950000e-02\n";
  const char* p_rect[4] = {
      "7.215377e+02 0.000000e+00 6.095593e+02 0.000000e+00 0.000000e+00 7.215377e+02 1.728540e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00",
      "7.215377e+02 0.000000e+00 6.095593e+02 -3.875744e+02 0.000000e+00 7.215377e+02 1.728540e+02 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00",
      "7.215377e+02 0.000000e+00 6.095593e+02 4.485728e+01 0.000000e+00 7.215377e+02 1.728540e+02 2.163791e-01 0.000000e+00 0.000000e+00 1.000000e+00 2.745884e-03",
      "7.215377e+02 0.000000e+00 6.095593e+02 -3.395242e+02 0.000000e+00 7.215377e+02 1.728540e+02 2.199936e+00 0.000000e+00 0.000000e+00 1.000000e+00 2.729905e-03"};
  for (int k = 0; k < 4; ++k) {
    const std::string c = "0" + std::to_string(k);
    t += "S_" + c + ": 1.392000e+03 5.120000e+02\n";
    t += "K_" + c + ": 9.842439e+02 0.000000e+00 6.900000e+02 0.000000e+00 9.808141e+02 2.331966e+02 0.000000e+00 0.000000e+00 1.000000e+00\n";
    t += "D_" + c + ": -3.728755e-01 2.037299e-01 2.219027e-03 1.383707e-03 -7.233722e-02\n";
    t += "R_" + c + ": 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00\n";
    t += "T_" + c + (k == 0 ? ": 0.000000e+00" : ": " + std::to_string(k) + ".000000e-01") + " 0.000000e+00 0.000000e+00\n";
    t += "S_rect_" + c + ": 1.242000e+03 3.750000e+02\n";
    t += "R_rect_" + c + (k == 0 ? ": 9.999239e-01 9.837760e-03 -7.445048e-03 -9.869795e-03 9.999421e-01 -4.278459e-03 7.402527e-03 4.351614e-03 9.999631e-01\n"
                                 : ": 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00 0.000000e+00 0.000000e+00 0.000000e+00 1.000000e+00\n");
    t += "P_rect_" + c + ": " + p_rect[k] + "\n";
  }
  return t;
}

inline std::string KittiVeloToCamText() {
  return "calib_time: 15-Mar-2012 11:37:16\n"
         "R: 7.533745e-03 -9.999714e-01 -6.166020e-04 1.480249e-02 7.280733e-04 -9.998902e-01 9.998621e-01 7.523790e-03 1.480755e-02\n"
         "T: -4.069766e-03 -7.631618e-02 -2.717806e-01\n"
         "delta_f: 0.000000e+00 0.000000e+00\n"
         "delta_c: 0.000000e+00 0.000000e+00\n";
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_KITTI_TEST_FILES_H_
