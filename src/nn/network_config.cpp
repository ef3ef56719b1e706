#include "src/nn/network_config.h"

#include <sstream>
#include <stdexcept>

namespace zdepth::nn {

namespace {
template <std::size_t N>
std::string Join(const std::array<int, N>& values) {
  std::ostringstream s;
  for (std::size_t i = 0; i < N; ++i) s << (i ? "," : "") << values[i];
  return s.str();
}
}  // namespace

std::string DepthNetConfig::Describe() const {
  std::ostringstream s;
  s << "DepthNet in=" << in_channels << " enc_k=" << Join(encoder_kernels) << " enc_c=" << Join(encoder_channels)
    << " dec_c=" << Join(decoder_channels) << " disp_scale=" << disparity_scale;
  return s.str();
}

std::string ConfidenceNetConfig::Describe() const {
  std::ostringstream s;
  s << "ConfidenceNet in=" << in_channels << " enc_k=" << Join(encoder_kernels) << " enc_c="
    << Join(encoder_channels) << " dec_c=" << Join(decoder_channels);
  return s.str();
}

void CheckNetworkInput(int batch, int height, int width, int multiple, const char* net) {
  if (batch < 1) throw std::invalid_argument(std::string(net) + ": batch must be >= 1, got " + std::to_string(batch));
  if (height < multiple || width < multiple || height % multiple != 0 || width % multiple != 0)
    throw std::invalid_argument(std::string(net) + ": input " + std::to_string(width) + "x" + std::to_string(height) +
                                " must have sides that are positive multiples of " + std::to_string(multiple));
}

}  // namespace zdepth::nn
