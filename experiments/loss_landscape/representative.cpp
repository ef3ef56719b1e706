#include "experiments/loss_landscape/representative.h"

#include <algorithm>
#include <functional>

namespace zdepth {
namespace {

// Index of the median record among those kept, by key; records.size() if none is kept.
size_t MedianBy(const std::vector<PixelRecord>& records, const std::function<bool(const PixelRecord&)>& keep,
                const std::function<double(const PixelRecord&)>& key) {
  std::vector<size_t> kept;
  for (size_t i = 0; i < records.size(); ++i)
    if (keep(records[i])) kept.push_back(i);
  if (kept.empty()) return records.size();
  std::stable_sort(kept.begin(), kept.end(),
                   [&](size_t a, size_t b) { return key(records[a]) < key(records[b]); });
  return kept[(kept.size() - 1) / 2];
}

}  // namespace

std::vector<Representative> ChooseRepresentatives(const std::vector<PixelRecord>& records, double edge_range) {
  const auto texture = [](const PixelRecord& r) { return r.texture; };
  const auto range = [](const PixelRecord& r) { return r.gt_range; };
  std::vector<Representative> chosen;
  const size_t low = MedianBy(records, [](const PixelRecord& r) { return r.texture_class == kLowTexture; }, texture);
  if (low < records.size()) chosen.push_back({"low texture", low});
  size_t edge = MedianBy(records, [&](const PixelRecord& r) { return IsDepthEdge(r, edge_range); }, range);
  if (edge == records.size() && !records.empty()) {
    edge = std::max_element(records.begin(), records.end(),
                            [](const PixelRecord& a, const PixelRecord& b) { return a.gt_range < b.gt_range; }) -
           records.begin();
  }
  if (edge < records.size()) chosen.push_back({"depth edge", edge});
  const size_t high = MedianBy(records, [](const PixelRecord& r) { return r.texture_class == kHighTexture; }, texture);
  if (high < records.size()) chosen.push_back({"high texture", high});
  return chosen;
}

}  // namespace zdepth
