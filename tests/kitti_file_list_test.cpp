// monodepth file lists: parsing (CRLF, blank lines, tabs), the paths derived from a KITTI
// raw left path, the writer, and errors naming the list file and the line.

#include "src/kitti/file_list.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

using testing::ErrorOf;
using testing::KittiTempDir;

const std::string kLeft = "2011_09_26/2011_09_26_drive_0002_sync/image_02/data/0000000069.jpg";
const std::string kRight = "2011_09_26/2011_09_26_drive_0002_sync/image_03/data/0000000069.jpg";

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(KittiFileList, ParsesMonodepthLinesWithCrlfBlankLinesAndTabs) {
  KittiTempDir dir;
  const std::string path = dir.Write("list.txt", kLeft + " " + kRight + "\r\n\r\n   \n" +
                                                     "a/b/image_02/data/1.png\ta/b/image_03/data/1.PNG  \r\n");
  const std::vector<StereoListEntry> entries = ReadStereoList(path);
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].left, kLeft);
  EXPECT_EQ(entries[0].right, kRight);
  EXPECT_EQ(entries[0].line, 1);
  EXPECT_EQ(entries[1].left, "a/b/image_02/data/1.png");
  EXPECT_EQ(entries[1].right, "a/b/image_03/data/1.PNG");
  EXPECT_EQ(entries[1].line, 4);  // lines 2 and 3 are blank
}

TEST(KittiFileList, WriterRoundTripsAndWritesOnePairPerLine) {
  KittiTempDir dir;
  const std::string path = dir.File("out.txt");
  WriteStereoList(path, {{kLeft, kRight, 0}, {"x/y/image_02/data/2.png", "x/y/image_03/data/2.png", 0}});
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, kLeft + " " + kRight + "\nx/y/image_02/data/2.png x/y/image_03/data/2.png\n");
  const auto back = ReadStereoList(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].left, "x/y/image_02/data/2.png");
  EXPECT_EQ(back[1].line, 2);
  EXPECT_THROW(WriteStereoList(dir.File("bad.txt"), {{"has space.png", "b.png", 0}}), std::invalid_argument);
  EXPECT_THROW(WriteStereoList(dir.File("bad.txt"), {{"", "b.png", 0}}), std::invalid_argument);
  EXPECT_THROW(WriteStereoList("/nonexistent/dir/list.txt", {{"a.png", "b.png", 0}}), std::runtime_error);
}

TEST(KittiFileList, ErrorsNameTheListFileAndTheLine) {
  KittiTempDir dir;
  const std::string one = dir.Write("one.txt", kLeft + " " + kRight + "\n\n" + kLeft + "\n");
  std::string e = ErrorOf([&] { ReadStereoList(one); });
  EXPECT_TRUE(Contains(e, "'" + one + "'") && Contains(e, "line 3") && Contains(e, "1 field")) << e;

  const std::string three = dir.Write("three.txt", kLeft + " " + kRight + " extra.png\n");
  e = ErrorOf([&] { ReadStereoList(three); });
  EXPECT_TRUE(Contains(e, three) && Contains(e, "line 1") && Contains(e, "3 field")) << e;

  const std::string bin = dir.Write("bin.txt", kLeft + " " + kRight + "\r\na/b/velodyne_points/data/1.bin " + kRight + "\r\n");
  e = ErrorOf([&] { ReadStereoList(bin); });
  EXPECT_TRUE(Contains(e, bin) && Contains(e, "line 2") && Contains(e, "1.bin")) << e;

  const std::string empty = dir.Write("empty.txt", "\n \r\n");
  e = ErrorOf([&] { ReadStereoList(empty); });
  EXPECT_TRUE(Contains(e, empty) && Contains(e, "no entries")) << e;

  const std::string missing = dir.File("missing.txt");
  e = ErrorOf([&] { ReadStereoList(missing); });
  EXPECT_TRUE(Contains(e, missing) && Contains(e, "no such file")) << e;
  EXPECT_THROW(ReadStereoList(missing), InputError);
  e = ErrorOf([&] { ReadStereoList(dir.path()); });
  EXPECT_TRUE(Contains(e, dir.path()) && Contains(e, "not a regular file")) << e;
}

TEST(KittiFileList, DerivesDateDriveCameraFrameAndTheOtherFiles) {
  const KittiRawFrame f = ParseKittiRawPath(kLeft);
  EXPECT_EQ(f.date, "2011_09_26");
  EXPECT_EQ(f.drive, "2011_09_26_drive_0002_sync");
  EXPECT_EQ(f.camera, 2);
  EXPECT_EQ(f.frame, "0000000069");
  EXPECT_EQ(f.extension, ".jpg");
  EXPECT_EQ(ParseKittiRawPath(kRight).camera, 3);
  EXPECT_EQ(ParseKittiRawPath("./" + kLeft).date, "2011_09_26");
  EXPECT_EQ(CalibrationDir(f), "2011_09_26");
  EXPECT_EQ(VelodynePath(f), "2011_09_26/2011_09_26_drive_0002_sync/velodyne_points/data/0000000069.bin");
  EXPECT_EQ(ImagePath(f, 3), kRight);
  EXPECT_EQ(GroundTruthDepthPath(f, 2),
            "2011_09_26/2011_09_26_drive_0002_sync/proj_depth/groundtruth/image_02/0000000069.png");
  EXPECT_EQ(ResolveDataPath("/data/kitti/", kLeft), "/data/kitti/" + kLeft);
  EXPECT_EQ(ResolveDataPath("/data/kitti", kLeft), "/data/kitti/" + kLeft);
}

TEST(KittiFileList, RejectsPathsThatAreNotKittiRawImages) {
  for (const std::string bad : {"2011_09_26/image_02/data/0000000069.jpg",
                                "2011_09_26/d/image_04/data/0000000069.jpg",
                                "2011_09_26/d/image_2/data/0000000069.jpg",
                                "2011_09_26/d/image_02/frames/0000000069.jpg",
                                "a/2011_09_26/d/image_02/data/0000000069.jpg"}) {
    const std::string e = ErrorOf([&] { ParseKittiRawPath(bad); });
    EXPECT_TRUE(Contains(e, bad)) << e;
  }
  EXPECT_THROW(ImagePath(ParseKittiRawPath(kLeft), 4), std::invalid_argument);
}

}  // namespace
}  // namespace zdepth::kitti
