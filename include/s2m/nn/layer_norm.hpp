// s2m::nn::layer_norm: per-row normalisation to zero mean and unit variance, then gain and bias
// (torch.nn.LayerNorm over the last dimension; biased variance, epsilon inside the square root).
#pragma once

#include <s2m/nn/detail/vec.hpp>

#include <cmath>
#include <cstddef>
#include <span>

namespace s2m::nn {

/// y[r] = (x[r] - mean) / sqrt(var + eps) * gain + bias for `rows` rows of `width` floats (row
/// strides ldx, ldy). In place (x == y) is allowed.
inline void layer_norm(const float* x, std::size_t rows, std::size_t width, std::size_t ldx,
                       std::span<const float> gain, std::span<const float> bias, float* y,
                       std::size_t ldy, float eps = 1e-5f) noexcept {
    using namespace detail;
    for (std::size_t r = 0; r < rows; ++r) {
        const float* in = x + r * ldx;
        float* out = y + r * ldy;
        std::size_t c = 0;
        vf s = vf{};
        for (; c + lanes <= width; c += lanes) s += loadu(in + c);
        float sum = hsum(s);
        for (; c < width; ++c) sum += in[c];
        const float mean = sum / float(width);
        vf q = vf{};
        const vf m = splat(mean);
        for (c = 0; c + lanes <= width; c += lanes) {
            const vf d = loadu(in + c) - m;
            q = fmadd(d, d, q);
        }
        float var = hsum(q);
        for (; c < width; ++c) var += (in[c] - mean) * (in[c] - mean);
        const float inv = 1.0f / std::sqrt(var / float(width) + eps);
        const vf iv = splat(inv);
        for (c = 0; c + lanes <= width; c += lanes)
            storeu(out + c, fmadd((loadu(in + c) - m) * iv, loadu(gain.data() + c), loadu(bias.data() + c)));
        for (; c < width; ++c) out[c] = (in[c] - mean) * inv * gain[c] + bias[c];
    }
}

}  // namespace s2m::nn
