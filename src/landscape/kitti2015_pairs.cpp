#include "src/landscape/kitti2015_pairs.h"

#include <filesystem>

#include "src/eval/kitti_test_set.h"

namespace zdepth {

std::vector<size_t> EvenlySpacedPositions(size_t total, int n) {
  if (n < 1) throw InputError("--pairs " + std::to_string(n) + " must be at least 1");
  if (static_cast<size_t>(n) > total) {
    throw InputError("--pairs " + std::to_string(n) + " exceeds the " + std::to_string(total) + " pairs available");
  }
  std::vector<size_t> positions;
  for (size_t i = 0; i < static_cast<size_t>(n); ++i) positions.push_back(i * total / n);
  return positions;
}

Kitti2015Selection SelectKitti2015Pairs(const std::string& kitti2015_dir, int n, double scale) {
  namespace fs = std::filesystem;
  TestSetOptions list;
  list.split = EvalSplit::kKitti;
  list.gt_path = kitti2015_dir;
  const std::vector<TestFrame> frames = ListTestFrames(list);
  Kitti2015Selection selection;
  selection.available = frames.size();
  selection.gt_folder = TestListSource(list);
  std::vector<size_t> positions;
  try {
    positions = EvenlySpacedPositions(frames.size(), n);
  } catch (const InputError& e) {
    throw InputError("ground truth folder '" + selection.gt_folder + "': " + e.what());
  }
  const fs::path training = fs::path(kitti2015_dir) / "training";
  for (size_t p : positions) {
    const std::string file = frames[p].name;  // <id>.png
    NamedPair pair;
    pair.name = fs::path(file).stem().string();
    pair.options.left_path = (training / "image_2" / file).string();
    pair.options.right_path = (training / "image_3" / file).string();
    pair.options.gt_path = frames[p].gt_file;
    pair.options.gt_scale = kKitti2015GtScale;
    pair.options.scale = scale;
    selection.pairs.push_back(pair);
  }
  return selection;
}

}  // namespace zdepth
