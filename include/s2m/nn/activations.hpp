// Element-wise activations of the nn kernels, in place over rows of a matrix: ReLU, GELU (the exact
// erf form, as PyTorch's nn.GELU() and BERT use) and PReLU (one slope, or one per channel).
#pragma once

#include <s2m/nn/detail/vec.hpp>

#include <cmath>
#include <cstddef>
#include <span>

namespace s2m::nn {

inline void relu(std::span<float> x) noexcept {
    for (float& v : x) v = v > 0.0f ? v : 0.0f;
}

/// x * Phi(x) with Phi the normal CDF: 0.5 x (1 + erf(x / sqrt 2)).
inline void gelu(std::span<float> x) noexcept {
    for (float& v : x) v = 0.5f * v * (1.0f + std::erf(v * 0.70710678118654752f));
}

/// PReLU over `rows` rows of `channels` values (row stride `stride`): x < 0 -> a x, with `slopes`
/// holding one slope (shared) or one per channel, as torch.nn.PReLU(num_parameters).
inline void prelu(float* x, std::size_t rows, std::size_t channels, std::size_t stride,
                  std::span<const float> slopes) noexcept {
    const bool shared = slopes.size() == 1;
    for (std::size_t r = 0; r < rows; ++r) {
        float* row = x + r * stride;
        for (std::size_t c = 0; c < channels; ++c) {
            const float a = shared ? slopes[0] : slopes[c];
            row[c] = row[c] >= 0.0f ? row[c] : a * row[c];
        }
    }
}

}  // namespace s2m::nn
