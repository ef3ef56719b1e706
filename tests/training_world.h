#ifndef ZDEPTH_TESTS_TRAINING_WORLD_H_
#define ZDEPTH_TESTS_TRAINING_WORLD_H_

// A small data set in KITTI's raw layout for the data-loader and training tests, made from
// the shipped Aloe pair: frame k is the pair's middle band cropped from column 30 k (the
// same crop of both views, so each frame is a rectified pair), area-resized to
// width x height and written as PNG under
//   <root>/2011_09_26/2011_09_26_drive_0001_sync/image_0{2,3}/data/<10 digits>.png
// with monodepth-style lists <root>/train_files.txt (all frames) and val_files.txt (the
// first two).

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "src/image/cv_convert.h"
#include "src/image/pyramid.h"
#include "src/io/stereo_pair.h"
#include "src/kitti/file_list.h"
#include "tests/test_images.h"

namespace zdepth::testing {

struct TrainingWorld {
  std::string root, train_list, val_list;
  std::vector<kitti::StereoListEntry> entries;
};

inline Image AloeFrame(const Image& full, int frame, int width, int height) {
  const int crop_w = 1100, crop_h = 641, x0 = 30 * frame, y0 = (full.height - crop_h) / 2;
  Image crop(crop_w, crop_h, full.channels);
  for (int c = 0; c < full.channels; ++c)
    for (int y = 0; y < crop_h; ++y)
      for (int x = 0; x < crop_w; ++x) crop.at(c, y, x) = full.at(c, y0 + y, x0 + x);
  return ResizeArea(crop, width, height);
}

inline TrainingWorld WriteTrainingWorld(const std::string& root, int frames, int width, int height) {
  static const Image left = LoadImageFile(SourcePath("data/middlebury/aloe/aloeL.jpg"), "Aloe");
  static const Image right = LoadImageFile(SourcePath("data/middlebury/aloe/aloeR.jpg"), "Aloe");
  TrainingWorld w;
  w.root = root;
  const std::string drive = "2011_09_26/2011_09_26_drive_0001_sync";
  for (const char* camera : {"image_02", "image_03"})
    std::filesystem::create_directories(root + "/" + drive + "/" + camera + "/data");
  for (int k = 0; k < frames; ++k) {
    char id[16];
    std::snprintf(id, sizeof(id), "%010d", k);
    kitti::StereoListEntry e;
    e.left = drive + "/image_02/data/" + id + ".png";
    e.right = drive + "/image_03/data/" + id + ".png";
    cv::imwrite(root + "/" + e.left, ToMat8U(AloeFrame(left, k, width, height)));
    cv::imwrite(root + "/" + e.right, ToMat8U(AloeFrame(right, k, width, height)));
    w.entries.push_back(e);
  }
  w.train_list = root + "/train_files.txt";
  w.val_list = root + "/val_files.txt";
  kitti::WriteStereoList(w.train_list, w.entries);
  kitti::WriteStereoList(w.val_list, {w.entries.begin(), w.entries.begin() + std::min(frames, 2)});
  return w;
}

}  // namespace zdepth::testing

#endif  // ZDEPTH_TESTS_TRAINING_WORLD_H_
