#ifndef ZDEPTH_SRC_DATA_STEREO_DATASET_H_
#define ZDEPTH_SRC_DATA_STEREO_DATASET_H_

// The pairs of a monodepth-style file list (src/kitti/file_list.h) under a data root, loaded
// at the network's input size: each view decoded (JPEG or PNG, src/io/stereo_pair.h) and
// area-resized to width x height (INTER_AREA, as the trainer's pyramid), RGB in [0, 1].
//
// Opening checks that every listed image exists, so a missing file is reported before any
// training starts, with the list file and its line.

#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/kitti/file_list.h"

namespace zdepth {

struct StereoSample {
  Image left, right;   // at the requested size
  int full_width = 0;  // the left file's size before resizing
  int full_height = 0;
};

class StereoDataset {
 public:
  // Throws InputError naming the list (and line) for an unreadable list, a bad line or a
  // listed image that does not exist.
  static StereoDataset Open(const std::string& data_path, const std::string& filenames_file);
  // Pairs given directly (e.g. single images for inference use left == right).
  StereoDataset(std::string data_path, std::string list_name, std::vector<kitti::StereoListEntry> entries);

  int size() const { return static_cast<int>(entries_.size()); }
  const kitti::StereoListEntry& entry(int i) const { return entries_[i]; }
  const std::string& data_path() const { return data_path_; }
  const std::string& list_name() const { return list_name_; }
  std::string LeftPath(int i) const;
  std::string RightPath(int i) const;

  // Throws InputError naming the file for an unreadable image or views of different sizes.
  StereoSample Load(int i, int width, int height) const;

 private:
  std::string data_path_, list_name_;
  std::vector<kitti::StereoListEntry> entries_;
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_DATA_STEREO_DATASET_H_
