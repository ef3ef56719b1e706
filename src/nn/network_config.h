#ifndef ZDEPTH_SRC_NN_NETWORK_CONFIG_H_
#define ZDEPTH_SRC_NN_NETWORK_CONFIG_H_

// Architecture tables of the two networks (paper, Section 3.2, Fig. "network1" and
// Section 3.6): per encoder block i = 1..7 a kernel size and a channel count, per decoder
// stage j = 7..1 an upconv channel count. Paper() is the published net; Half() halves every
// channel count (about 1/4 of the multiply-accumulates, for CPU experiments); Quarter()
// quarters them (about 1/16, the study's net on CPUs without AVX-512); Tiny() keeps
// every layer, skip and head but only a few channels, for finite-difference checks and tests.

#include <array>
#include <string>

namespace zdepth::nn {

constexpr int kEncoderBlocks = 7;
constexpr int kDisparityScales = 4;  // full, 1/2, 1/4, 1/8

struct DepthNetConfig {
  int in_channels = 3;
  std::array<int, kEncoderBlocks> encoder_kernels{7, 5, 3, 3, 3, 3, 3};
  std::array<int, kEncoderBlocks> encoder_channels{32, 64, 128, 256, 512, 512, 512};
  // Upconv channels of stages 7, 6, ..., 1.
  std::array<int, kEncoderBlocks> decoder_channels{512, 512, 256, 128, 64, 32, 16};
  double disparity_scale = 0.3;  // heads: disparity_scale * sigmoid(conv), a fraction of width

  static DepthNetConfig Paper() { return DepthNetConfig(); }
  static DepthNetConfig Half() {
    DepthNetConfig c;
    for (int& n : c.encoder_channels) n /= 2;
    for (int& n : c.decoder_channels) n /= 2;
    return c;
  }
  static DepthNetConfig Quarter() {
    DepthNetConfig c;
    for (int& n : c.encoder_channels) n /= 4;
    for (int& n : c.decoder_channels) n /= 4;
    return c;
  }
  static DepthNetConfig Tiny() {
    DepthNetConfig c;
    c.encoder_channels = {3, 4, 5, 6, 6, 5, 4};
    c.decoder_channels = {5, 4, 4, 3, 3, 3, 2};
    return c;
  }
  // One line naming every architectural number; checkpoints store and compare it.
  std::string Describe() const;
};

// ConfidenceNet: encoder blocks 1..5 of the DepthNet table, then five upconvs (nearest x2 +
// 3x3 conv, ELU) without skips and a 3x3 conv to one channel with a sigmoid at full resolution.
struct ConfidenceNetConfig {
  int in_channels = 3;
  std::array<int, 5> encoder_kernels{7, 5, 3, 3, 3};
  std::array<int, 5> encoder_channels{32, 64, 128, 256, 512};
  std::array<int, 5> decoder_channels{256, 128, 64, 32, 16};

  static ConfidenceNetConfig Paper() { return ConfidenceNetConfig(); }
  static ConfidenceNetConfig Half() {
    ConfidenceNetConfig c;
    for (int& n : c.encoder_channels) n /= 2;
    for (int& n : c.decoder_channels) n /= 2;
    return c;
  }
  static ConfidenceNetConfig Quarter() {
    ConfidenceNetConfig c;
    for (int& n : c.encoder_channels) n /= 4;
    for (int& n : c.decoder_channels) n /= 4;
    return c;
  }
  static ConfidenceNetConfig Tiny() {
    ConfidenceNetConfig c;
    c.encoder_channels = {3, 4, 5, 6, 6};
    c.decoder_channels = {5, 4, 3, 3, 2};
    return c;
  }
  std::string Describe() const;
};

// Throws std::invalid_argument unless batch >= 1 and both sides are positive multiples of
// `multiple` (2^halvings of the net's encoder), naming the net and the offending size.
void CheckNetworkInput(int batch, int height, int width, int multiple, const char* net);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_NETWORK_CONFIG_H_
