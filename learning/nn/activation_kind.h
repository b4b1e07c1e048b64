#pragma once
/// @file
/// Activation: the hidden-layer nonlinearities, as a plain enum the SIMD kernels can
/// share (they must not include Eigen; see dense_kernels.h).

namespace safedock::nn {

/// Element-wise nonlinearity of a hidden layer.
enum class Activation { kIdentity, kTanh, kRelu };

}  // namespace safedock::nn
