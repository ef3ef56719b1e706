#include "src/optimize/disparity_fields.h"

#include "src/image/pyramid.h"

namespace zdepth {

Image FieldToImage(const std::vector<double>& field, int width, int height) {
  Image image(width, height, 1);
  for (std::size_t i = 0; i < field.size(); ++i) image.data[i] = static_cast<float>(field[i]);
  return image;
}

DisparityFields UpsampleFields(const DisparityFields& coarse, int width, int height) {
  DisparityFields fine(width, height);
  const double scale = DisparityScale(coarse.width, width);
  for (View v : {View::kLeft, View::kRight}) {
    const Image up = ResizeArea(FieldToImage(coarse.of(v), coarse.width, coarse.height), width, height);
    std::vector<double>& out = fine.of(v);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = scale * up.data[i];
  }
  return fine;
}

}  // namespace zdepth
