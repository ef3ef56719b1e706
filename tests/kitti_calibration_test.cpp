// KITTI calibration files: every key parsed (text values included), typed accessors with
// KITTI's row-by-row storage, the writer's keys and number format, exact read-back, and
// errors naming the file and the key (missing key, malformed number, wrong count) or line.

#include "src/kitti/calibration.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

using testing::ErrorOf;
using testing::KittiCamToCamText;
using testing::KittiTempDir;
using testing::KittiVeloToCamText;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(KittiCalibration, ParsesEveryKeyOfBothFilesIncludingText) {
  KittiTempDir dir;
  const CalibrationFile c2c = CalibrationFile::Read(dir.Write("c2c.txt", KittiCamToCamText()));
  // calib_time + corner_dist + 8 keys for each of the 4 cameras.
  EXPECT_EQ(c2c.entries().size(), 34u);
  EXPECT_EQ(c2c.Text("calib_time"), "09-Jan-2012 13:57:47");
  EXPECT_DOUBLE_EQ(c2c.Number("corner_dist"), 0.0995);
  const CalibrationFile v2c = CalibrationFile::Read(dir.Write("v2c.txt", KittiVeloToCamText()));
  EXPECT_EQ(v2c.entries().size(), 5u);
  EXPECT_EQ(v2c.Text("calib_time"), "15-Mar-2012 11:37:16");
  EXPECT_TRUE(v2c.Has("delta_c"));
  EXPECT_FALSE(v2c.Has("delta"));
}

TEST(KittiCalibration, TypedAccessorsReadMatricesRowByRow) {
  const CalibrationFile c2c = CalibrationFile::Parse(KittiCamToCamText(), "c2c");
  const Matrix34d p2 = RectifiedProjection(c2c, 2);
  EXPECT_DOUBLE_EQ(p2(0, 0), 721.5377);
  EXPECT_DOUBLE_EQ(p2(0, 2), 609.5593);
  EXPECT_DOUBLE_EQ(p2(0, 3), 44.85728);
  EXPECT_DOUBLE_EQ(p2(1, 3), 0.2163791);   // 8th value
  EXPECT_DOUBLE_EQ(p2(2, 3), 0.002745884); // 12th value
  EXPECT_DOUBLE_EQ(p2(2, 2), 1.0);
  const Eigen::Matrix3d r_rect = RectifyingRotation(c2c);
  EXPECT_DOUBLE_EQ(r_rect(0, 1), 0.00983776);   // 2nd value
  EXPECT_DOUBLE_EQ(r_rect(1, 0), -0.009869795); // 4th value
  EXPECT_EQ(RectifiedImageSize(c2c, 2), Eigen::Vector2i(1242, 375));

  const CalibrationFile v2c = CalibrationFile::Parse(KittiVeloToCamText(), "v2c");
  EXPECT_DOUBLE_EQ(VeloToCamRotation(v2c)(0, 1), -0.9999714);
  EXPECT_DOUBLE_EQ(VeloToCamRotation(v2c)(2, 0), 0.9998621);
  EXPECT_DOUBLE_EQ(VeloToCamTranslation(v2c)(2), -0.2717806);

  const CamToCamCalibration typed = CamToCamFromFile(c2c);
  EXPECT_EQ(typed.calib_time, "09-Jan-2012 13:57:47");
  EXPECT_EQ(typed.cameras[3].P_rect, RectifiedProjection(c2c, 3));
  EXPECT_DOUBLE_EQ(typed.cameras[1].T(0), 0.1);
  EXPECT_DOUBLE_EQ(typed.cameras[0].D(4), -0.07233722);
  EXPECT_DOUBLE_EQ(typed.cameras[2].K(1, 2), 233.1966);
  const VeloToCamCalibration velo = VeloToCamFromFile(v2c);
  const Eigen::Matrix4d t = velo.Transform();
  EXPECT_DOUBLE_EQ(t(1, 2), -0.9998902);
  EXPECT_DOUBLE_EQ(t(1, 3), -0.07631618);
  EXPECT_EQ(t.row(3), Eigen::RowVector4d(0, 0, 0, 1));
}

TEST(KittiCalibration, ToleratesCrlfBlankLinesRunsOfSpacesAndSigns) {
  const CalibrationFile f = CalibrationFile::Parse(
      "calib_time: 09-Jan-2012 13:57:47\r\n\r\n  S_rect_02 :  +1.242000e+03\t 375 \r\n", "crlf");
  EXPECT_EQ(f.Text("calib_time"), "09-Jan-2012 13:57:47");
  EXPECT_EQ(RectifiedImageSize(f, 2), Eigen::Vector2i(1242, 375));
  EXPECT_EQ(f.entries()[1].line, 3);
}

TEST(KittiCalibration, WriterWritesEveryKittiKeyInKittisFormat) {
  KittiTempDir dir;
  const CamToCamCalibration c2c = CamToCamFromFile(CalibrationFile::Parse(KittiCamToCamText(), "c2c"));
  const VeloToCamCalibration v2c = VeloToCamFromFile(CalibrationFile::Parse(KittiVeloToCamText(), "v2c"));
  const std::string c2c_path = dir.File("calib_cam_to_cam.txt");
  const std::string v2c_path = dir.File("calib_velo_to_cam.txt");
  WriteCamToCamCalibration(c2c_path, c2c);
  WriteVeloToCamCalibration(v2c_path, v2c);
  // With KITTI's 6 digits the files come back byte for byte as KITTI formats them.
  EXPECT_EQ(ReadText(c2c_path), KittiCamToCamText());
  EXPECT_EQ(ReadText(v2c_path), KittiVeloToCamText());
  // Key order: KITTI's.
  const CalibrationFile written = CalibrationFile::Read(c2c_path);
  EXPECT_EQ(written.entries()[0].key, "calib_time");
  EXPECT_EQ(written.entries()[1].key, "corner_dist");
  const char* per_camera[8] = {"S_", "K_", "D_", "R_", "T_", "S_rect_", "R_rect_", "P_rect_"};
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < 8; ++i) {
      EXPECT_EQ(written.entries()[2 + 8 * k + i].key, std::string(per_camera[i]) + "0" + std::to_string(k));
    }
  }
}

TEST(KittiCalibration, SixteenDigitsReadBackBitExactly) {
  KittiTempDir dir;
  CamToCamCalibration c;
  c.calib_time = "01-Jan-2026 00:00:00";
  c.corner_dist = 0.1;
  for (int k = 0; k < 4; ++k) {
    c.cameras[k].P_rect << 1.0 / 3.0, 0, 2.0 / 7.0, -1e-17 * k, 0, 1.0 / 3.0, 5.5, 0, 0, 0, 1, 1.0 / 9.0;
    c.cameras[k].R_rect = Eigen::Matrix3d::Identity() * (1.0 + 1e-15);
    c.cameras[k].D << 1.0 / 11, 2.0 / 13, 3.0 / 17, 4.0 / 19, 5.0 / 23;
  }
  VeloToCamCalibration v;
  v.calib_time = "x";
  v.R << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  v.T << 0.1, 0.2, -0.27;
  WriteCamToCamCalibration(dir.File("c.txt"), c, 16);
  WriteVeloToCamCalibration(dir.File("v.txt"), v, 16);
  const CamToCamCalibration cb = ReadCamToCamCalibration(dir.File("c.txt"));
  const VeloToCamCalibration vb = ReadVeloToCamCalibration(dir.File("v.txt"));
  EXPECT_EQ(cb.calib_time, c.calib_time);
  EXPECT_EQ(cb.corner_dist, c.corner_dist);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(cb.cameras[k].P_rect, c.cameras[k].P_rect);
    EXPECT_EQ(cb.cameras[k].R_rect, c.cameras[k].R_rect);
    EXPECT_EQ(cb.cameras[k].D, c.cameras[k].D);
  }
  EXPECT_EQ(vb.R, v.R);
  EXPECT_EQ(vb.T, v.T);
}

TEST(KittiCalibration, ErrorsNameTheFileAndTheKey) {
  KittiTempDir dir;
  const std::string c2c = KittiCamToCamText();
  struct Case {
    std::string text;
    std::string expected[3];
  };
  const Case cases[] = {
      {Replace(c2c, "R_rect_00:", "R_rect_0O:"), {"key 'R_rect_00'", "missing", ""}},
      {Replace(c2c, "4.485728e+01", "4.48x728e+01"), {"key 'P_rect_02'", "malformed number '4.48x728e+01'", "value 4"}},
      {Replace(c2c, "4.485728e+01", "nan"), {"key 'P_rect_02'", "malformed number 'nan'", ""}},
      {Replace(c2c, "4.485728e+01", "1e999"), {"key 'P_rect_02'", "malformed number '1e999'", ""}},
      {Replace(c2c, "4.485728e+01 ", ""), {"key 'P_rect_02'", "expected 12 numbers", "found 11"}},
      {Replace(c2c, "D_01: -3.728755e-01", "D_01: -3.728755e-01 1"), {"key 'D_01'", "expected 5 numbers", "found 6"}},
      {Replace(c2c, "corner_dist: 9.950000e-02", "corner_dist:"), {"key 'corner_dist'", "found 0", ""}},
  };
  for (const Case& c : cases) {
    const std::string path = dir.Write("bad.txt", c.text);
    const std::string e = ErrorOf([&] { ReadCamToCamCalibration(path); });
    EXPECT_TRUE(Contains(e, "'" + path + "'")) << e;
    for (const std::string& part : c.expected) EXPECT_TRUE(Contains(e, part)) << e << " lacks " << part;
    EXPECT_THROW(ReadCamToCamCalibration(path), InputError);
  }
  const std::string v2c_path = dir.Write("v.txt", Replace(KittiVeloToCamText(), "T: ", "t: "));
  const std::string e = ErrorOf([&] { ReadVeloToCamCalibration(v2c_path); });
  EXPECT_TRUE(Contains(e, v2c_path) && Contains(e, "key 'T'") && Contains(e, "missing")) << e;

  const std::string missing = dir.File("calib_cam_to_cam.txt");
  const std::string m = ErrorOf([&] { ReadCamToCamCalibration(missing); });
  EXPECT_TRUE(Contains(m, missing) && Contains(m, "no such file")) << m;
}

TEST(KittiCalibration, LineErrorsNameTheFileAndTheLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"calib_time: x\n\nR 1 0 0\n", "line 3: no ':'"},
      {"calib_time: x\n: 1 2\n", "line 2: empty key"},
      {"R: 1\nT: 2\nR: 3\n", "line 3: key 'R' repeats line 1"},
      {std::string("R: 1\nT: 2\0\n", 11), "line 2: contains a NUL byte"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string e = ErrorOf([&] { CalibrationFile::Parse(text, "/some/calib.txt"); });
    EXPECT_TRUE(Contains(e, "'/some/calib.txt'") && Contains(e, expected)) << e;
  }
}

TEST(KittiCalibration, ManyKeysParseInLinearTime) {
  // Duplicate detection is a hash lookup: 50,000 keys parse at once, not in 1.25e9 comparisons.
  std::string text;
  for (int i = 0; i < 50000; ++i) text += "key" + std::to_string(i) + ": " + std::to_string(i) + "\n";
  const CalibrationFile f = CalibrationFile::Parse(text, "many");
  EXPECT_EQ(f.entries().size(), 50000u);
  EXPECT_EQ(f.Number("key49999"), 49999.0);
}

TEST(KittiCalibration, RectifiedImageSizeMustBeWholePositiveNumbers) {
  for (const std::string value : {"1242.5 375", "0 375", "-1242 375", "1242 1e30"}) {
    const CalibrationFile f = CalibrationFile::Parse("S_rect_02: " + value + "\n", "s.txt");
    const std::string e = ErrorOf([&] { RectifiedImageSize(f, 2); });
    EXPECT_TRUE(Contains(e, "'s.txt'") && Contains(e, "key 'S_rect_02'")) << e;
  }
  EXPECT_THROW(RectifiedProjection(CalibrationFile::Parse("", "e"), 4), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth::kitti
