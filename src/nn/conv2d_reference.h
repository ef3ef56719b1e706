#ifndef ZDEPTH_SRC_NN_CONV2D_REFERENCE_H_
#define ZDEPTH_SRC_NN_CONV2D_REFERENCE_H_

// The convolution of conv2d.h written as the formula's loops, for any scalar: what the double
// gradient checks differentiate, and the oracle the fast float kernels are tested against.
//   forward  pre(n,o,y,x) = b(o) + sum_{i,ky,kx} W(o,i,ky,kx) in(n, i, s y + ky - p, s x + kx - p)
//   backward g = dout * act'(out);  db(o) += sum g;  dW(o,i,ky,kx) += sum_{n,y,x} g(n,o,y,x) in(...)
//            din(n, i, s y + ky - p, s x + kx - p) += W(o,i,ky,kx) g(n,o,y,x)

#include "src/nn/conv2d.h"

namespace zdepth::nn {

template <typename T>
void Conv2dForwardReference(const Conv2dShape& s, const T* in, const T* weight, const T* bias, T* out);

template <typename T>
void Conv2dBackwardReference(const Conv2dShape& s, const T* in, const T* weight, const T* out, T* dout, T* din,
                             bool accumulate_din, T* dweight, T* dbias);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_CONV2D_REFERENCE_H_
