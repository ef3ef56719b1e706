#include "src/data/stereo_dataset.h"

#include <filesystem>
#include <utility>

#include "src/image/pyramid.h"
#include "src/io/stereo_pair.h"

namespace zdepth {

StereoDataset::StereoDataset(std::string data_path, std::string list_name, std::vector<kitti::StereoListEntry> entries)
    : data_path_(std::move(data_path)), list_name_(std::move(list_name)), entries_(std::move(entries)) {}

StereoDataset StereoDataset::Open(const std::string& data_path, const std::string& filenames_file) {
  StereoDataset d(data_path, filenames_file, kitti::ReadStereoList(filenames_file));
  for (int i = 0; i < d.size(); ++i)
    for (const std::string& path : {d.LeftPath(i), d.RightPath(i)})
      if (!std::filesystem::is_regular_file(path))
        throw InputError("file list '" + filenames_file + "' line " + std::to_string(d.entry(i).line) + ": image '" +
                         path + "' does not exist");
  return d;
}

std::string StereoDataset::LeftPath(int i) const { return kitti::ResolveDataPath(data_path_, entries_[i].left); }
std::string StereoDataset::RightPath(int i) const { return kitti::ResolveDataPath(data_path_, entries_[i].right); }

StereoSample StereoDataset::Load(int i, int width, int height) const {
  const std::string left_path = LeftPath(i), right_path = RightPath(i);
  const Image left = LoadImageFile(left_path, "left image");
  const Image right = LoadImageFile(right_path, "right image");
  if (left.width != right.width || left.height != right.height || left.channels != right.channels)
    throw InputError("right image '" + right_path + "': size " + std::to_string(right.width) + "x" +
                     std::to_string(right.height) + " differs from left image '" + left_path + "' (" +
                     std::to_string(left.width) + "x" + std::to_string(left.height) + ")");
  StereoSample s;
  s.full_width = left.width;
  s.full_height = left.height;
  s.left = ResizeArea(left, width, height);
  s.right = ResizeArea(right, width, height);
  return s;
}

}  // namespace zdepth
