#ifndef ZDEPTH_TESTS_CONV_LAYOUT_SCOPE_H_
#define ZDEPTH_TESTS_CONV_LAYOUT_SCOPE_H_

// A test's kernel layout (conv2d.h, ConvLayout), the one in use before restored when the scope
// ends, also when a failed ASSERT leaves the test early.

#include "src/nn/conv2d.h"

namespace zdepth::nn {

class ConvLayoutScope {
 public:
  explicit ConvLayoutScope(ConvLayout layout) : saved_(ActiveConvLayout()) { SetConvLayout(layout); }
  ~ConvLayoutScope() { SetConvLayout(saved_); }
  ConvLayoutScope(const ConvLayoutScope&) = delete;
  ConvLayoutScope& operator=(const ConvLayoutScope&) = delete;

 private:
  const ConvLayout saved_;
};

}  // namespace zdepth::nn

#endif  // ZDEPTH_TESTS_CONV_LAYOUT_SCOPE_H_
