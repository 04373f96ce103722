// Multi-head scaled dot-product self-attention over one sequence, with an additive mask and
// optional learned relative-position keys (Qin et al. 2022; the Progressive Mask Transformer shares
// one (2 T_max - 1) x d_head table across heads and layers):
//
//   logits[i][j] = (q_i . k_j + q_i . R[j - i + T_max - 1]) / sqrt(d_head) + mask[i][j]
//   ctx_i        = softmax_j(logits[i]) . V
//
// O(T^2 d) time with O(T d_head) scratch: keys are transposed once per head so that one query's
// logits over all keys are vector lanes, and the relative term reads a contiguous window of the
// transposed table (the window slides by one per query); no T x T x d temporary is ever formed.
#pragma once

#include <s2m/nn/detail/vec.hpp>

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace s2m::nn {

/// A learned relative-position key table [2 max_tokens - 1 x head_dim], transposed and padded for
/// the attention kernel.
class relative_keys {
public:
    relative_keys() = default;
    relative_keys(std::span<const float> table, std::size_t max_tokens, std::size_t head_dim)
        : max_tokens_(max_tokens), head_dim_(head_dim), stride_(2 * max_tokens - 1 + detail::lanes),
          data_(head_dim * stride_, 0.0f) {
        for (std::size_t r = 0; r + 1 < 2 * max_tokens; ++r)
            for (std::size_t c = 0; c < head_dim; ++c) data_[c * stride_ + r] = table[r * head_dim + c];
    }
    std::size_t max_tokens() const noexcept { return max_tokens_; }
    std::size_t head_dim() const noexcept { return head_dim_; }
    std::size_t stride() const noexcept { return stride_; }
    const float* transposed() const noexcept { return data_.data(); }
    bool empty() const noexcept { return data_.empty(); }

private:
    std::size_t max_tokens_ = 0, head_dim_ = 0, stride_ = 0;
    std::vector<float> data_;
};

inline constexpr std::size_t max_head_dim = 256;  // BERT-large has 64, the PMT 32

/// Floats of scratch that attention() needs for `tokens` tokens of `head_dim` (at most max_head_dim).
constexpr std::size_t attention_scratch(std::size_t tokens, std::size_t head_dim) noexcept {
    const std::size_t padded = detail::round_up(tokens, detail::lanes);
    return head_dim * padded + padded;
}

/// ctx[T x d] (row stride ldc) from the fused projections qkv[T x 3d] (row stride ldq; q, k, v side
/// by side, head h in columns [h d_head, (h+1) d_head) of each). `mask` is [T x T] additive (row
/// stride ldm) or null; `rel` is null or a table with max_tokens >= T. `scratch` has at least
/// attention_scratch(T, d / heads) floats.
inline void attention(const float* qkv, std::size_t tokens, std::size_t model, std::size_t heads,
                      std::size_t ldq, const float* mask, std::size_t ldm, const relative_keys* rel,
                      float* ctx, std::size_t ldc, std::span<float> scratch) noexcept {
    using namespace detail;
    const std::size_t dh = model / heads;
    const std::size_t tp = round_up(tokens, lanes);
    float* kt = scratch.data();       // [dh x tp], keys of one head transposed
    float* logits = kt + dh * tp;     // [tp]
    const float scale = 1.0f / std::sqrt(float(dh));
    const std::size_t vec_dh = dh / lanes * lanes;
    vf qb[max_head_dim];
    constexpr std::size_t max_vec = max_head_dim / lanes;
    for (std::size_t h = 0; h < heads; ++h) {
        const float* q0 = qkv + h * dh;
        const float* k0 = qkv + model + h * dh;
        const float* v0 = qkv + 2 * model + h * dh;
        for (std::size_t c = 0; c < dh; ++c) {
            float* row = kt + c * tp;
            for (std::size_t j = 0; j < tokens; ++j) row[j] = k0[j * ldq + c];
            for (std::size_t j = tokens; j < tp; ++j) row[j] = 0.0f;
        }
        for (std::size_t i = 0; i < tokens; ++i) {
            const float* q = q0 + i * ldq;
            const float* rt = rel ? rel->transposed() + (rel->max_tokens() - 1 - i) : nullptr;
            const std::size_t rs = rel ? rel->stride() : 0;
            // The query's values broadcast once, not once per block of keys.
            for (std::size_t c = 0; c < dh; ++c) qb[c] = splat(q[c] * scale);
            for (std::size_t jb = 0; jb < tp; jb += lanes) {
                vf acc = vf{};
                if (rt) {
                    for (std::size_t c = 0; c < dh; ++c) acc = fmadd(qb[c], loadu(kt + c * tp + jb) + loadu(rt + c * rs + jb), acc);
                } else {
                    for (std::size_t c = 0; c < dh; ++c) acc = fmadd(qb[c], loadu(kt + c * tp + jb), acc);
                }
                storeu(logits + jb, acc);
            }
            if (mask)
                for (std::size_t j = 0; j < tokens; ++j) logits[j] += mask[i * ldm + j];
            float mx = logits[0];
            for (std::size_t j = 1; j < tokens; ++j) mx = logits[j] > mx ? logits[j] : mx;
            for (std::size_t j = tokens; j < tp; ++j) logits[j] = -1e30f;
            vf sum = vf{};
            const vf m = splat(mx);
            for (std::size_t jb = 0; jb < tp; jb += lanes) {
                const vf e = vexp(loadu(logits + jb) - m);
                storeu(logits + jb, e);
                sum += e;
            }
            const float inv = 1.0f / hsum(sum);
            float* out = ctx + i * ldc + h * dh;
            vf acc[max_vec];
            const std::size_t nv = vec_dh / lanes;
            for (std::size_t v = 0; v < nv; ++v) acc[v] = vf{};
            for (std::size_t c = vec_dh; c < dh; ++c) out[c] = 0.0f;
            for (std::size_t j = 0; j < tokens; ++j) {
                const vf p = splat(logits[j]);
                const float* vj = v0 + j * ldq;
                for (std::size_t v = 0; v < nv; ++v) acc[v] = fmadd(p, loadu(vj + v * lanes), acc[v]);
                for (std::size_t c = vec_dh; c < dh; ++c) out[c] += logits[j] * vj[c];
            }
            for (std::size_t v = 0; v < nv; ++v) storeu(out + v * lanes, acc[v] * inv);
            for (std::size_t c = vec_dh; c < dh; ++c) out[c] *= inv;
        }
    }
}

}  // namespace s2m::nn
