#ifndef ZDEPTH_SRC_NN_ACTIVATION_H_
#define ZDEPTH_SRC_NN_ACTIVATION_H_

// Element-wise layers, each a forward/backward pair over n contiguous values (any shape).
// Backward passes take the forward *output*, which is all they need, so forward may run in
// place and the pre-activation need not be cached:
//   ELU (alpha 1)   y = x (x > 0), e^x - 1 (x <= 0)      dy/dx = 1 (y > 0), y + 1 (y <= 0)
//   scaled sigmoid  y = s / (1 + e^-x)                    dy/dx = y (1 - y / s)
//   scale           y = s x                               dy/dx = s
// The disparity heads are 0.3 sigmoid (paper, Fig. "network1" / Godard et al.), i.e. sigmoid
// then scale; the convolutions apply these as their epilogue (src/nn/conv2d.h) through the
// same functions. In-place calls (y == x, dx == dy) are allowed.

#include <cstddef>

namespace zdepth::nn {

enum class Activation { kIdentity, kElu, kSigmoid };

template <typename T>
void EluForward(const T* x, T* y, std::size_t n);
template <typename T>
void EluBackward(const T* y, const T* dy, T* dx, std::size_t n);

template <typename T>
void SigmoidForward(const T* x, T* y, std::size_t n, T scale = T(1));
template <typename T>
void SigmoidBackward(const T* y, const T* dy, T* dx, std::size_t n, T scale = T(1));

template <typename T>
void ScaleForward(const T* x, T* y, std::size_t n, T scale);
template <typename T>
void ScaleBackward(const T* dy, T* dx, std::size_t n, T scale);

// y = act(x) and dx = dy * act'(y) for the three activations (scale: sigmoid's s).
template <typename T>
void ActivationForward(Activation act, const T* x, T* y, std::size_t n, T scale);
template <typename T>
void ActivationBackward(Activation act, const T* y, const T* dy, T* dx, std::size_t n, T scale);

}  // namespace zdepth::nn

#endif  // ZDEPTH_SRC_NN_ACTIVATION_H_
