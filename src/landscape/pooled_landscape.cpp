#include "src/landscape/pooled_landscape.h"

#include <algorithm>
#include <cmath>

namespace zdepth {

double MaxKnownGt(const Image& gt) {
  double m = 0.0;
  for (float v : gt.data)
    if (std::isfinite(v)) m = std::max(m, static_cast<double>(v));
  return m;
}

DisparitySweep SweepFor(const SweepRequest& request, double max_gt) {
  const double d_max = request.d_max >= 0.0 ? request.d_max : max_gt + request.margin;
  return MakeSweep(request.d_min, d_max, request.step);
}

std::vector<PixelRecord> AnalysePair(const StereoPair& pair, const LandscapeImages& images,
                                     const DisparitySweep& sweep, const DrawOptions& draw, int pair_index,
                                     const std::function<void(int, int)>& progress) {
  const std::vector<PixelSite> sites =
      DrawPixels(CandidatePixels(pair.gt, draw.border, sweep), draw.pixels, draw.seed);
  std::vector<PixelRecord> records = AnalyseSites(images, pair.gt, sites, sweep, draw.neighbourhood, progress);
  for (PixelRecord& r : records) r.pair = pair_index;
  return records;
}

PooledLandscape AnalysePooled(const std::vector<NamedPair>& pairs, const SweepRequest& request,
                              const DrawOptions& draw, const std::function<void(int, int, int)>& progress) {
  if (pairs.empty()) throw InputError("no stereo pair to analyse");
  double max_gt = 0.0;
  for (const NamedPair& p : pairs) {
    const StereoPair pair = LoadStereoPair(p.options);
    if (!pair.has_gt()) throw InputError("stereo pair " + p.name + ": no ground truth given");
    max_gt = std::max(max_gt, MaxKnownGt(pair.gt));
  }
  PooledLandscape pooled;
  pooled.sweep = SweepFor(request, max_gt);
  for (size_t k = 0; k < pairs.size(); ++k) {
    const StereoPair pair = LoadStereoPair(pairs[k].options);
    const LandscapeImages images = LandscapeImages::FromPair(pair.left, pair.right);
    const int index = static_cast<int>(k);
    pooled.candidates.push_back(
        static_cast<int>(CandidatePixels(pair.gt, draw.border, pooled.sweep).size()));
    std::vector<PixelRecord> records;
    try {
      records = AnalysePair(pair, images, pooled.sweep, draw, index, [&](int done, int total) {
        if (progress) progress(index, done, total);
      });
    } catch (const InputError& e) {
      throw InputError("ground truth '" + pairs[k].options.gt_path + "': " + e.what());
    }
    pooled.records.insert(pooled.records.end(), records.begin(), records.end());
  }
  return pooled;
}

}  // namespace zdepth
