#include "src/inference/predictor.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "src/data/augmentation.h"
#include "src/inference/disparity_post_process.h"
#include "src/io/stereo_pair.h"
#include "src/nn/checkpoint.h"

namespace zdepth {

namespace {

RunRecord ReadRecord(const std::string& checkpoint) {
  try {
    return DecodeRunRecord(nn::ReadCheckpointMetadata(checkpoint), checkpoint);
  } catch (const nn::CheckpointError& e) {
    throw InputError(e.what());
  }
}

NetworkSize NetOf(const RunRecord& r, const std::string& checkpoint) {
  NetworkSize net;
  const auto it = r.options.find("net");
  if (it == r.options.end() || !ParseNetworkSize(it->second, &net))
    throw InputError("checkpoint '" + checkpoint + "': its run record names no known --net");
  return net;
}

int IntOption(const RunRecord& r, const std::string& key, const std::string& checkpoint) {
  const auto it = r.options.find(key);
  if (it == r.options.end()) throw InputError("checkpoint '" + checkpoint + "': run record without '" + key + "'");
  return std::stoi(it->second);
}

}  // namespace

Predictor::Predictor(const std::string& checkpoint)
    : record_(ReadRecord(checkpoint)),
      net_(NetOf(record_, checkpoint)),
      input_width_(IntOption(record_, "input_width", checkpoint)),
      input_height_(IntOption(record_, "input_height", checkpoint)),
      has_confidence_(record_.options.count("train_confidence") && record_.options.at("train_confidence") == "true"),
      depth_(DepthConfigFor(net_)),
      confidence_(ConfidenceConfigFor(net_)) {
  try {
    nn::LoadCheckpoint(checkpoint, {{"depthnet", depth_.config().Describe(), &depth_.parameters(), nullptr},
                                    {"confidencenet", confidence_.config().Describe(), &confidence_.parameters(), nullptr}});
  } catch (const nn::CheckpointError& e) {
    throw InputError(e.what());
  }
}

std::vector<Prediction> Predictor::Predict(const std::vector<const Image*>& images) {
  if (images.empty()) return {};
  const Image& first = *images[0];
  const int n = static_cast<int>(images.size()), c = first.channels, h = first.height, w = first.width;
  const std::size_t item = first.data.size(), plane = first.plane_size();
  // Items 0..n-1 the images, n..2n-1 their mirrors.
  input_.resize(2 * n * item);
  for (int b = 0; b < n; ++b) {
    const Image& im = *images[b];
    if (im.width != w || im.height != h || im.channels != c)
      throw std::invalid_argument("Predictor: image " + std::to_string(b) + " differs in size from image 0");
    std::copy(im.data.begin(), im.data.end(), input_.begin() + b * item);
    Image mirrored = im;
    MirrorHorizontally(&mirrored);
    std::copy(mirrored.data.begin(), mirrored.data.end(), input_.begin() + (n + b) * item);
  }
  depth_.Forward(input_.data(), 2 * n, h, w);
  if (has_confidence_) confidence_.Forward(input_.data(), n, h, w);
  const float* d = depth_.disparity(0).data();  // (2n, 2, h, w), channel 0 the left view
  std::vector<Prediction> out(n);
  for (int b = 0; b < n; ++b) {
    Prediction& p = out[b];
    p.disparity = Image(w, h, 1);
    p.disparity_pp = Image(w, h, 1);
    const float* direct = d + static_cast<std::size_t>(b) * 2 * plane;
    const float* flipped = d + static_cast<std::size_t>(n + b) * 2 * plane;
    std::copy(direct, direct + plane, p.disparity.data.begin());
    PostProcessDisparity(direct, flipped, h, w, p.disparity_pp.data.data());
    if (has_confidence_) {
      p.confidence = Image(w, h, 1);
      const float* conf = confidence_.confidence().data() + b * plane;
      std::copy(conf, conf + plane, p.confidence.data.begin());
    }
  }
  return out;
}

}  // namespace zdepth
