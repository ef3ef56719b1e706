// Determinism (issue 10, section 5): the same seed gives byte-identical files, whatever the
// number of threads; another seed gives other images and depth.

#include <gtest/gtest.h>

#include <omp.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>

#include "tests/synthetic_world_fixture.h"

namespace zdepth {
namespace {

using testing::KittiTempDir;

// Relative path -> bytes of every file under root.
std::map<std::string, std::string> ReadTree(const std::string& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    files[std::filesystem::relative(e.path(), root).string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

world::WorldOptions Options(const std::string& out) {
  world::WorldOptions o = testing::TinyWorldOptions(out);
  o.frames = 2;
  return o;
}

TEST(SyntheticWorldDeterminism, SameSeedGivesByteIdenticalFilesWithAnyThreadCount) {
  KittiTempDir a, b, c;
  world::GenerateWorld(Options(a.path()), nullptr);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  world::GenerateWorld(Options(b.path()), nullptr);
  omp_set_num_threads(threads);
  world::WorldOptions other = Options(c.path());
  other.seed = 2;
  world::GenerateWorld(other, nullptr);

  const auto first = ReadTree(a.path()), second = ReadTree(b.path()), third = ReadTree(c.path());
  ASSERT_GT(first.size(), 30u);
  ASSERT_EQ(first.size(), second.size());
  for (const auto& [name, bytes] : first) {
    ASSERT_TRUE(second.count(name)) << name;
    EXPECT_TRUE(bytes == second.at(name)) << name << " differs between two runs with seed 1";
  }
  // Another seed: every image, depth map and scan differs (calibration and lists do not).
  ASSERT_EQ(first.size(), third.size());
  int compared = 0;
  for (const auto& [name, bytes] : first) {
    const bool data = name.find("/data/") != std::string::npos || name.find("proj_depth") != std::string::npos;
    if (!data) continue;
    ++compared;
    EXPECT_FALSE(bytes == third.at(name)) << name << " is the same with seeds 1 and 2";
  }
  EXPECT_GE(compared, 2 * 2 * 4);
}

}  // namespace
}  // namespace zdepth
