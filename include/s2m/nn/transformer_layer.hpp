// s2m::nn::transformer_layer: one encoder layer, self-attention then a two-layer feed-forward
// network, each with a residual connection and a layer norm; pre-norm (x + f(LN(x)), the Progressive
// Mask Transformer, as Qin et al. 2022) or post-norm (LN(x + f(x)), BERT). It works in place on the
// token matrix and takes its temporaries from a caller's scratch buffer: no allocation per call.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/nn/activations.hpp>
#include <s2m/nn/attention.hpp>
#include <s2m/nn/gemm.hpp>
#include <s2m/nn/layer_norm.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace s2m::nn {

enum class activation { relu, gelu };
enum class norm_placement { pre, post };

/// The weights of one layer, PyTorch layouts ([out x in] matrices): q, k and v fused as [3d x d].
struct transformer_layer_weights {
    std::span<const float> qkv_weight, qkv_bias, out_weight, out_bias;
    std::span<const float> norm1_gain, norm1_bias, norm2_gain, norm2_bias;
    std::span<const float> ffn1_weight, ffn1_bias, ffn2_weight, ffn2_bias;
};

class transformer_layer {
public:
    transformer_layer() = default;
    transformer_layer(const transformer_layer_weights& w, std::size_t model, std::size_t heads, std::size_t ffn,
                      activation act, norm_placement norm, float eps)
        : model_(model), heads_(heads), ffn_(ffn), act_(act), norm_(norm), eps_(eps),
          qkv_(w.qkv_weight, 3 * model, model, w.qkv_bias), out_(w.out_weight, model, model, w.out_bias),
          ffn1_(w.ffn1_weight, ffn, model, w.ffn1_bias), ffn2_(w.ffn2_weight, model, ffn, w.ffn2_bias),
          norm1_gain_(w.norm1_gain.begin(), w.norm1_gain.end()), norm1_bias_(w.norm1_bias.begin(), w.norm1_bias.end()),
          norm2_gain_(w.norm2_gain.begin(), w.norm2_gain.end()), norm2_bias_(w.norm2_bias.begin(), w.norm2_bias.end()) {
        if (heads == 0 || model % heads != 0)
            throw error("", "d_model " + std::to_string(model) + " is not a multiple of " + std::to_string(heads) + " heads");
        if (model / heads > max_head_dim)
            throw error("", "head width " + std::to_string(model / heads) + " is over the kernels' " +
                                std::to_string(max_head_dim));
    }

    std::size_t model() const noexcept { return model_; }
    std::size_t heads() const noexcept { return heads_; }
    std::size_t ffn() const noexcept { return ffn_; }

    /// Floats of scratch forward() needs for `tokens` tokens.
    std::size_t scratch_size(std::size_t tokens) const noexcept {
        const std::size_t wide = 3 * model_ > ffn_ ? 3 * model_ : ffn_;
        return tokens * model_ * 2 + tokens * wide + attention_scratch(tokens, model_ / heads_);
    }

    /// h [tokens x d] in place. `mask` [tokens x tokens] additive or null (row stride ldm); `rel` null
    /// or a relative-key table.
    void forward(float* h, std::size_t tokens, const float* mask, std::size_t ldm, const relative_keys* rel,
                 std::span<float> scratch) const noexcept {
        const std::size_t d = model_;
        float* t = scratch.data();          // [T x d]
        float* ctx = t + tokens * d;        // [T x d]
        float* wide = ctx + tokens * d;     // [T x max(3d, ffn)]
        const std::size_t wide_n = 3 * d > ffn_ ? 3 * d : ffn_;
        std::span<float> att(wide + tokens * wide_n, attention_scratch(tokens, d / heads_));
        const float* in = h;
        if (norm_ == norm_placement::pre) {
            layer_norm(h, tokens, d, d, norm1_gain_, norm1_bias_, t, d, eps_);
            in = t;
        }
        gemm(in, tokens, d, qkv_, wide, 3 * d);
        attention(wide, tokens, d, heads_, 3 * d, mask, ldm, rel, ctx, d, att);
        gemm(ctx, tokens, d, out_, h, d, epilogue::accumulate);
        if (norm_ == norm_placement::post) layer_norm(h, tokens, d, d, norm1_gain_, norm1_bias_, h, d, eps_);
        in = h;
        if (norm_ == norm_placement::pre) {
            layer_norm(h, tokens, d, d, norm2_gain_, norm2_bias_, t, d, eps_);
            in = t;
        }
        if (act_ == activation::relu) {
            gemm(in, tokens, d, ffn1_, wide, ffn_, epilogue::relu);
        } else {
            gemm(in, tokens, d, ffn1_, wide, ffn_);
            gelu({wide, tokens * ffn_});
        }
        gemm(wide, tokens, ffn_, ffn2_, h, d, epilogue::accumulate);
        if (norm_ == norm_placement::post) layer_norm(h, tokens, d, d, norm2_gain_, norm2_bias_, h, d, eps_);
    }

private:
    std::size_t model_ = 0, heads_ = 1, ffn_ = 0;
    activation act_ = activation::relu;
    norm_placement norm_ = norm_placement::pre;
    float eps_ = 1e-5f;
    packed_matrix qkv_, out_, ffn1_, ffn2_;
    std::vector<float> norm1_gain_, norm1_bias_, norm2_gain_, norm2_bias_;
};

}  // namespace s2m::nn
