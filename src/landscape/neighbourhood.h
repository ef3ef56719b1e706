#ifndef ZDEPTH_SRC_LANDSCAPE_NEIGHBOURHOOD_H_
#define ZDEPTH_SRC_LANDSCAPE_NEIGHBOURHOOD_H_

// What surrounds a pixel, for splitting the landscape statistics: how textured the left
// view is around it (the paper's claim concerns texture-less regions) and whether a depth
// edge runs through it (its claim about thin structures, and its patch-size paragraph:
// large patches "cannot recover accurate depth at ... depth discontinuities").

#include <vector>

#include "src/image/image.h"

namespace zdepth {

// |grad I| of a one-channel image by central differences,
//   g(x, y) = sqrt(((I(x+1,y) - I(x-1,y)) / 2)^2 + ((I(x,y+1) - I(x,y-1)) / 2)^2),
// neighbours clamped to the edge (one-sided at the border).
Image GradientMagnitude(const Image& grey);

// Mean of channel 0 of map over the window x window square centred at (x, y), clipped to
// the image. window is odd.
double WindowMean(const Image& map, int x, int y, int window);

// max - min of the known (> 0) GT disparities in the window x window square centred at
// (x, y), clipped to the image; 0 if fewer than two are known.
double GtRangeInWindow(const Image& gt, int x, int y, int window);

enum TextureClass { kLowTexture = 0, kMidTexture = 1, kHighTexture = 2 };

// Rank tertiles: the values sorted ascending (ties by index), the first third of the
// ranks is low, the next third mid, the rest high: class of rank r = floor(3 r / n).
// Rank-based so the three classes have equal sizes (+-1) even when values tie.
std::vector<TextureClass> TertileClasses(const std::vector<double>& values);

}  // namespace zdepth

#endif  // ZDEPTH_SRC_LANDSCAPE_NEIGHBOURHOOD_H_
