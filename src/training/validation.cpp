#include "src/training/validation.h"

#include <algorithm>
#include <vector>

#include "src/trainer/stereo_batch.h"

namespace zdepth {

ValidationResult ValidateLosses(Trainer* trainer, const StereoDataset& pairs, int batch_size, int width, int height) {
  ValidationResult r;
  StereoBatch batch;
  for (int first = 0; first < pairs.size(); first += batch_size) {
    const int n = std::min(batch_size, pairs.size() - first);
    std::vector<StereoSample> samples;
    for (int i = 0; i < n; ++i) samples.push_back(pairs.Load(first + i, width, height));
    std::vector<const Image*> lefts, rights;
    for (const StereoSample& s : samples) {
      lefts.push_back(&s.left);
      rights.push_back(&s.right);
    }
    batch.Set(lefts, rights);
    const StepReport e = trainer->Evaluate(batch);
    r.total += n * e.depth.total;
    r.pm += n * e.depth.pm;
    r.vr += n * e.depth.vr;
    r.ds += n * e.depth.ds;
    r.dc += n * e.depth.dc;
    r.conf += n * e.confidence;
    r.pairs += n;
  }
  for (double* v : {&r.total, &r.pm, &r.vr, &r.ds, &r.dc, &r.conf}) *v /= std::max(r.pairs, 1);
  return r;
}

}  // namespace zdepth
