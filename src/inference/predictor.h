#ifndef ZDEPTH_SRC_INFERENCE_PREDICTOR_H_
#define ZDEPTH_SRC_INFERENCE_PREDICTOR_H_

// Inference with a training checkpoint (src/training/training_run.h): the networks named in
// its run record are built, their weights loaded (the optimizer state is ignored), and each
// image is run together with its mirror image, for monodepth's post-processing.

#include <string>
#include <vector>

#include "src/image/image.h"
#include "src/nn/confidence_net.h"
#include "src/nn/depth_net.h"
#include "src/training/run_state.h"
#include "src/training/training_options.h"

namespace zdepth {

struct Prediction {
  Image disparity;     // (1, H, W): left-view disparity, fraction of the width
  Image disparity_pp;  // post-processed (src/inference/disparity_post_process.h)
  Image confidence;    // (1, H, W) in (0, 1); empty if the run did not train ConfidenceNet
};

class Predictor {
 public:
  // Throws InputError naming the checkpoint if it is missing, corrupt, holds no training-run
  // record, or does not match the networks of its record.
  explicit Predictor(const std::string& checkpoint);

  NetworkSize net() const { return net_; }
  int input_width() const { return input_width_; }
  int input_height() const { return input_height_; }
  bool has_confidence() const { return has_confidence_; }
  const RunRecord& record() const { return record_; }

  // images: all of one size, sides multiples of 128 (the network input). One forward pass
  // of DepthNet on the images and their mirrors, one of ConfidenceNet on the images.
  std::vector<Prediction> Predict(const std::vector<const Image*>& images);

 private:
  RunRecord record_;
  NetworkSize net_ = NetworkSize::kPaper;
  int input_width_ = 0, input_height_ = 0;
  bool has_confidence_ = false;
  nn::DepthNet<float> depth_;
  nn::ConfidenceNet<float> confidence_;
  std::vector<float> input_;
};

}  // namespace zdepth

#endif  // ZDEPTH_SRC_INFERENCE_PREDICTOR_H_
