// NumPy .npy float32 (N, H, W): a 1x2x3 file built byte by byte, format versions 1.0 and
// 2.0, header dict variants, the writer's bytes, and every bad input naming the file.

#include "src/kitti/npy.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "src/io/stereo_pair.h"
#include "tests/kitti_test_files.h"

namespace zdepth::kitti {
namespace {

using testing::ErrorOf;
using testing::KittiTempDir;

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// 0.5, 1, 2, -1, 0.25, 3 as little-endian IEEE-754 binary32.
const std::string kSixFloats("\x00\x00\x00\x3F" "\x00\x00\x80\x3F" "\x00\x00\x00\x40"
                             "\x00\x00\x80\xBF" "\x00\x00\x80\x3E" "\x00\x00\x40\x40", 24);

// A version 1.0 file: magic, 1, 0, header length (uint16 LE), header, data.
std::string NpyV1(const std::string& dict, const std::string& data, bool pad = true) {
  std::string header = dict;
  if (pad) {
    while ((10 + header.size() + 1) % 64 != 0) header += ' ';
    header += '\n';
  }
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header + data;
}

const std::string kDict = "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), }";

TEST(KittiNpy, ReadsAHandBuilt1x2x3ArrayInCOrder) {
  KittiTempDir dir;
  const std::string bytes = NpyV1(kDict, kSixFloats);
  ASSERT_EQ(bytes.size(), 128u + 24u);  // 10 + 62-byte dict + spaces + newline = 128
  const NpyFloatStack s = ReadNpyFloatStack(dir.Write("a.npy", bytes));
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(s.height, 2);
  EXPECT_EQ(s.width, 3);
  const Image im = s.Slice(0);
  // Row 0: 0.5 1 2; row 1: -1 0.25 3.
  EXPECT_EQ(im.at(0, 0, 0), 0.5f);
  EXPECT_EQ(im.at(0, 0, 2), 2.0f);
  EXPECT_EQ(im.at(0, 1, 0), -1.0f);
  EXPECT_EQ(im.at(0, 1, 1), 0.25f);
  EXPECT_EQ(im.at(0, 1, 2), 3.0f);
  EXPECT_THROW(s.Slice(1), std::out_of_range);
}

TEST(KittiNpy, AcceptsVersion2HeadersAndDictVariants) {
  // Version 2.0: uint32 header length; double quotes, other key order, no trailing comma,
  // no padding, a shape written as Python 2 longs.
  const std::string dict = "{\"shape\": (2L, 1L, 3L), \"fortran_order\": False, \"descr\": \"<f4\"}";
  std::string bytes("\x93NUMPY\x02\x00", 8);
  bytes += std::string(1, static_cast<char>(dict.size())) + std::string("\x00\x00\x00", 3) + dict + kSixFloats;
  const NpyFloatStack s = ParseNpyFloatStack(bytes, "v2.npy");
  EXPECT_EQ(s.count, 2);
  EXPECT_EQ(s.height, 1);
  EXPECT_EQ(s.width, 3);
  EXPECT_EQ(s.Slice(1).at(0, 0, 0), -1.0f);  // 4th value starts the second map
  // An empty stack is a valid array.
  EXPECT_EQ(ParseNpyFloatStack(NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (0, 5, 7), }", ""), "e").count, 0);
}

TEST(KittiNpy, WriterProducesNumpysVersion1Layout) {
  NpyFloatStack s;
  s.count = 1;
  s.height = 2;
  s.width = 3;
  s.data = {0.5f, 1.0f, 2.0f, -1.0f, 0.25f, 3.0f};
  EXPECT_EQ(NpyFloatStackBytes(s), NpyV1(kDict, kSixFloats));
  KittiTempDir dir;
  const std::string path = dir.File("w.npy");
  NpyFloatStack big;
  big.count = 3;
  big.height = 5;
  big.width = 7;
  for (int i = 0; i < 105; ++i) big.data.push_back(0.1f * i - 3.0f);
  WriteNpyFloatStack(path, big);
  const NpyFloatStack back = ReadNpyFloatStack(path);
  EXPECT_EQ(back.count, 3);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.data, big.data);
  s.data.pop_back();
  EXPECT_THROW(NpyFloatStackBytes(s), std::invalid_argument);
  const NpyFloatStack stacked = StackImages({big.Slice(0), big.Slice(2)});
  EXPECT_EQ(stacked.count, 2);
  EXPECT_EQ(stacked.Slice(1).data, big.Slice(2).data);
  EXPECT_THROW(StackImages({big.Slice(0), Image(2, 2, 1)}), std::invalid_argument);
}

TEST(KittiNpy, RankTwoOnlyWhenAsked) {
  const std::string bytes = NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }", kSixFloats);
  const std::string e = ErrorOf([&] { ParseNpyFloatStack(bytes, "/p/r2.npy"); });
  EXPECT_TRUE(Contains(e, "'/p/r2.npy'") && Contains(e, "rank 2")) << e;
  NpyReadOptions options;
  options.accept_rank2 = true;
  const NpyFloatStack s = ParseNpyFloatStack(bytes, "r2", options);
  EXPECT_EQ(s.count, 1);
  EXPECT_EQ(s.height, 2);
  EXPECT_EQ(s.width, 3);
}

TEST(KittiNpy, BadFilesNameTheFileAndTheReason) {
  KittiTempDir dir;
  const std::string f8_data = kSixFloats + kSixFloats;  // 6 doubles' worth of bytes
  const std::pair<std::string, std::string> cases[] = {
      {NpyV1("{'descr': '<f8', 'fortran_order': False, 'shape': (1, 2, 3), }", f8_data), "dtype '<f8'"},
      {NpyV1("{'descr': '>f4', 'fortran_order': False, 'shape': (1, 2, 3), }", kSixFloats), "big-endian"},
      {NpyV1("{'descr': '|u1', 'fortran_order': False, 'shape': (1, 2, 3), }", kSixFloats), "dtype '|u1'"},
      {NpyV1("{'descr': '<f4', 'fortran_order': True, 'shape': (1, 2, 3), }", kSixFloats), "fortran_order"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (6,), }", kSixFloats), "rank 1"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 1, 2, 3), }", kSixFloats), "rank 4"},
      {NpyV1(kDict, kSixFloats.substr(0, 23)), "truncated"},
      {NpyV1(kDict, kSixFloats.substr(0, 20)), "truncated"},
      {NpyV1(kDict, kSixFloats + "x"), "the file has 25"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (100000, 100000, 100000), }", kSixFloats), "truncated"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (99999999999, 1, 1), }", kSixFloats), "too large"},
      {NpyV1("{'descr': '<f4', 'shape': (1, 2, 3), }", kSixFloats), "needs the keys"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3), 'x': 1}", kSixFloats), "unexpected key 'x'"},
      {NpyV1("{'descr': '<f4', 'fortran_order': No, 'shape': (1, 2, 3), }", kSixFloats), "True or False"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (1, -2, 3), }", kSixFloats), "non-negative integer"},
      {NpyV1("{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2, 3)", kSixFloats), "expected"},
      {"\x93NUMPZ\x01\x00\x10\x00" + kDict, "bad magic"},
      {"PK\x03\x04 a zip (.npz) file", "bad magic"},
      {"", "bad magic"},
      {std::string("\x93NUMPY\x04\x00\x10\x00", 10) + kDict, "version 4.0"},
      {std::string("\x93NUMPY\x01\x00", 8), "truncated before the header length"},
      {std::string("\x93NUMPY\x01\x00\xff\x7f", 10) + kDict, "longer than the file"},
  };
  for (const auto& [bytes, reason] : cases) {
    const std::string path = dir.Write("bad.npy", bytes);
    const std::string e = ErrorOf([&] { ReadNpyFloatStack(path); });
    EXPECT_TRUE(Contains(e, "npy '" + path + "'") && Contains(e, reason)) << e << " lacks " << reason;
    EXPECT_THROW(ReadNpyFloatStack(path), InputError);
  }
  const std::string missing = dir.File("disparities.npy");
  const std::string e = ErrorOf([&] { ReadNpyFloatStack(missing); });
  EXPECT_TRUE(Contains(e, missing) && Contains(e, "no such file")) << e;
}

}  // namespace
}  // namespace zdepth::kitti
