// s2m::nn::progressive_mask_transformer: the motion in-betweening network of Story-to-Motion's
// appendix A, its forward pass on the nn kernels. The architecture (d_model, heads, layers, FFN
// width, window T, iterations) is read from the weights file's tensor shapes; tools/train/model.py
// defines the same network in PyTorch and writes the file.
//
// A window holds T frames of D_in = D_out + 1 values: a frame's state (6D rotations, root position,
// contacts: D_out values, any layout the trainer chose) and a last column that is 1 for a frame to
// generate (its state holds a placeholder, e.g. interpolation) and 0 for a known frame (context or
// target). One pass:
//
//   tokens  = enc2(PReLU(enc0(x)))                  the input projection
//           + kpe2(PReLU(kpe0(dprev, dnext)))       keyframe positional encoding (hidden width 512)
//           + step[i]                               the learned embedding of iteration i
//   L pre-norm layers, attention with the shared relative-key table and the dynamic mask
//   state   = x[:, :D_out] + dec2(PReLU(dec0(LN(tokens))))   a residual over the pass's input
//
// and r passes of the one network: each pass's generated frames are the next pass's input. The
// dynamic attention mask: pass i of r (i = 0..r-1) hides, as attention keys, the central
// n - floor(n i / r) of the n frames to generate, so the first pass hides them all and later passes
// reveal the frames next to the keyframes first. The weights' metadata may ask instead for
// "mask_schedule": "layer" (the ablation without progressive generation: layer l of L hides the
// central n - floor(n l / L)) or "none" (no mask).
//
//   s2m::nn::progressive_mask_transformer net(s2m::nn::safetensors::load("pmt.safetensors"));
//   net.forward(window, 81, out);          // window: 81 x net.input_width(), out: 81 x net.output_width()
//
// forward() uses buffers sized at construction for the largest window: no allocation per call, and
// one network object per thread.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/nn/activations.hpp>
#include <s2m/nn/attention.hpp>
#include <s2m/nn/gemm.hpp>
#include <s2m/nn/layer_norm.hpp>
#include <s2m/nn/safetensors.hpp>
#include <s2m/nn/transformer_layer.hpp>

#include <algorithm>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace s2m::nn {

enum class mask_schedule { iteration, layer, none };

/// The frames hidden from attention: of the n flagged frames (in order), the central
/// n - floor(n * step / steps). `hidden[t]` is set for those and cleared for every other frame.
inline void central_hidden(std::span<const unsigned char> generate, std::size_t step, std::size_t steps,
                           std::span<unsigned char> hidden) noexcept {
    std::size_t n = 0;
    for (unsigned char g : generate) n += g != 0;
    const std::size_t hide = steps == 0 ? n : n - n * step / steps;
    const std::size_t first = (n - hide) / 2;
    std::size_t rank = 0;
    for (std::size_t t = 0; t < generate.size(); ++t) {
        hidden[t] = 0;
        if (!generate[t]) continue;
        hidden[t] = rank >= first && rank < first + hide;
        ++rank;
    }
}

/// Distances (in frames) from each frame to the nearest known frame at or before it and at or after
/// it; 0 and 0 for a known frame. With no known frame on a side, the window's edge stands in.
inline void keyframe_distances(std::span<const unsigned char> generate, std::span<float> out) noexcept {
    const std::size_t t_count = generate.size();
    std::size_t prev = 0;
    for (std::size_t t = 0; t < t_count; ++t) {
        if (!generate[t]) prev = t;
        out[2 * t] = float(t - prev);
    }
    std::size_t next = t_count - 1;
    for (std::size_t t = t_count; t-- > 0;) {
        if (!generate[t]) next = t;
        out[2 * t + 1] = float(next - t);
    }
}

class progressive_mask_transformer {
public:
    /// Masked attention logits: large and finite, so that exp() gives exactly 0 without infinities.
    static constexpr float hidden_logit = -1e9f;

    explicit progressive_mask_transformer(const safetensors& w) {
        const auto& enc0 = w.shape("encoder.0.weight");
        const auto& enc2 = w.shape("encoder.2.weight");
        if (enc0.size() != 2 || enc2.size() != 2) throw error::at_pointer(w.name(), "/encoder.0.weight/shape", "must be a matrix");
        model_ = enc2[0];
        input_ = enc0[1];
        const auto& rel = w.shape("rel_pos");
        if (rel.size() != 2 || rel[0] % 2 == 0) throw error::at_pointer(w.name(), "/rel_pos/shape", "must be [2T-1, d_head]");
        max_tokens_ = (rel[0] + 1) / 2;
        if (max_tokens_ > 4096)  // the buffers grow with T^2
            throw error::at_pointer(w.name(), "/rel_pos/shape", "a window of " + std::to_string(max_tokens_) + " frames; at most 4096");
        const std::size_t dh = rel[1];
        if (dh == 0 || model_ % dh != 0)
            throw error::at_pointer(w.name(), "/rel_pos/shape", "d_head " + std::to_string(dh) + " does not divide d_model " + std::to_string(model_));
        heads_ = model_ / dh;
        const auto& step = w.shape("step_embedding");
        if (step.size() != 2 || step[0] == 0) throw error::at_pointer(w.name(), "/step_embedding/shape", "must be [iterations, d_model]");
        iterations_ = step[0];
        const auto& kpe0 = w.shape("kpe.0.weight");
        if (kpe0.size() != 2) throw error::at_pointer(w.name(), "/kpe.0.weight/shape", "must be a matrix");
        kpe_hidden_ = kpe0[0];
        const auto& dec2 = w.shape("decoder.2.weight");
        if (dec2.size() != 2) throw error::at_pointer(w.name(), "/decoder.2.weight/shape", "must be a matrix");
        output_ = dec2[0];
        if (output_ + 1 != input_)
            throw error::at_pointer(w.name(), "/decoder.2.weight/shape",
                                    "outputs " + std::to_string(output_) + " values a frame, the input has " + std::to_string(input_) +
                                        " (the state plus the generate flag)");
        while (w.contains("layers." + std::to_string(layers_.size()) + ".norm1.weight")) {
            const std::string p = "layers." + std::to_string(layers_.size()) + ".";
            if (layers_.empty()) {
                const auto& f = w.shape(p + "ffn.0.weight");
                if (f.size() != 2) throw error::at_pointer(w.name(), "/" + p + "ffn.0.weight/shape", "must be a matrix");
                ffn_ = f[0];
            }
            const std::size_t d = model_;
            transformer_layer_weights lw{
                w.require(p + "attn.qkv.weight", {3 * d, d}), w.require(p + "attn.qkv.bias", {3 * d}),
                w.require(p + "attn.out.weight", {d, d}),     w.require(p + "attn.out.bias", {d}),
                w.require(p + "norm1.weight", {d}),           w.require(p + "norm1.bias", {d}),
                w.require(p + "norm2.weight", {d}),           w.require(p + "norm2.bias", {d}),
                w.require(p + "ffn.0.weight", {ffn_, d}),     w.require(p + "ffn.0.bias", {ffn_}),
                w.require(p + "ffn.2.weight", {d, ffn_}),     w.require(p + "ffn.2.bias", {d})};
            layers_.emplace_back(lw, d, heads_, ffn_, activation::relu, norm_placement::pre, 1e-5f);
        }
        if (layers_.empty()) throw error::at_pointer(w.name(), "/layers.0.norm1.weight", "tensor is missing (no layer)");
        const std::size_t d = model_;
        enc0_ = packed_matrix(w.require("encoder.0.weight", {d, input_}), d, input_, w.require("encoder.0.bias", {d}));
        enc2_ = packed_matrix(w.require("encoder.2.weight", {d, d}), d, d, w.require("encoder.2.bias", {d}));
        kpe0_ = packed_matrix(w.require("kpe.0.weight", {kpe_hidden_, 2}), kpe_hidden_, 2, w.require("kpe.0.bias", {kpe_hidden_}));
        kpe2_ = packed_matrix(w.require("kpe.2.weight", {d, kpe_hidden_}), d, kpe_hidden_, w.require("kpe.2.bias", {d}));
        dec0_ = packed_matrix(w.require("decoder.0.weight", {d, d}), d, d, w.require("decoder.0.bias", {d}));
        dec2_ = packed_matrix(w.require("decoder.2.weight", {output_, d}), output_, d, w.require("decoder.2.bias", {output_}));
        enc_slope_ = slopes(w, "encoder.1.weight", d);
        kpe_slope_ = slopes(w, "kpe.1.weight", kpe_hidden_);
        dec_slope_ = slopes(w, "decoder.1.weight", d);
        const auto se = w.require("step_embedding", {iterations_, d});
        step_.assign(se.begin(), se.end());
        const auto fg = w.require("final_norm.weight", {d}), fb = w.require("final_norm.bias", {d});
        final_gain_.assign(fg.begin(), fg.end());
        final_bias_.assign(fb.begin(), fb.end());
        rel_ = relative_keys(w.require("rel_pos", {2 * max_tokens_ - 1, dh}), max_tokens_, dh);
        if (auto s = w.metadata("mask_schedule")) {
            if (*s == "iteration") schedule_ = mask_schedule::iteration;
            else if (*s == "layer") schedule_ = mask_schedule::layer;
            else if (*s == "none") schedule_ = mask_schedule::none;
            else throw error::at_pointer(w.name(), "/__metadata__/mask_schedule", "'" + *s + "' is not iteration, layer or none");
        }
        // Buffers for the largest window.
        const std::size_t t = max_tokens_;
        const std::size_t wide = std::max({d, kpe_hidden_, output_});
        cur_.resize(t * input_);
        kd_.resize(2 * t);
        tokens_.resize(t * d);
        kpe_.resize(t * d);
        head_.resize(t * output_);
        wide_.resize(t * wide);
        mask_.resize(t * t);
        generate_.resize(t);
        hidden_.resize(t);
        scratch_.resize(layers_.front().scratch_size(t));
    }

    std::size_t input_width() const noexcept { return input_; }
    std::size_t output_width() const noexcept { return output_; }
    std::size_t max_tokens() const noexcept { return max_tokens_; }
    std::size_t iterations() const noexcept { return iterations_; }
    std::size_t model() const noexcept { return model_; }
    std::size_t heads() const noexcept { return heads_; }
    std::size_t layers() const noexcept { return layers_.size(); }
    std::size_t ffn() const noexcept { return ffn_; }
    mask_schedule schedule() const noexcept { return schedule_; }
    /// Overrides the weights' schedule (the ablations run one network under another schedule).
    void set_schedule(mask_schedule s) noexcept { schedule_ = s; }

    /// Multiply-adds of one pass over `tokens` tokens (for GFLOP/s figures: 2 flops each).
    double multiply_adds(std::size_t tokens) const noexcept {
        const double t = double(tokens), d = double(model_);
        const double per_layer = t * d * 3 * d + 2 * t * t * d /* qk (+rel) and pv */ + t * t * d + t * d * d + 2 * t * d * double(ffn_);
        return double(layers_.size()) * per_layer + t * (double(input_) * d + d * d + 2 * double(kpe_hidden_) + double(kpe_hidden_) * d +
                                                         d * d + d * double(output_));
    }

    /// Runs `passes` passes (0: as many as the network has step embeddings) over x [tokens x
    /// input_width()] and writes out [tokens x output_width()]: known frames copied from x, the frames
    /// to generate from the last pass.
    void forward(std::span<const float> x, std::size_t tokens, std::span<float> out, std::size_t passes = 0) {
        if (tokens == 0 || tokens > max_tokens_)
            throw error("", "a window of " + std::to_string(tokens) + " frames; this network takes 1 to " + std::to_string(max_tokens_));
        if (x.size() < tokens * input_ || out.size() < tokens * output_)
            throw error("", "the window needs " + std::to_string(tokens * input_) + " input and " +
                                std::to_string(tokens * output_) + " output floats");
        if (passes == 0) passes = iterations_;
        if (passes > iterations_)
            throw error("", std::to_string(passes) + " passes; this network has step embeddings for " + std::to_string(iterations_));
        const std::size_t d = model_;
        std::copy(x.begin(), x.begin() + std::ptrdiff_t(tokens * input_), cur_.begin());
        for (std::size_t t = 0; t < tokens; ++t) generate_[t] = x[t * input_ + output_] > 0.5f;
        const std::span<const unsigned char> gen(generate_.data(), tokens);
        keyframe_distances(gen, kd_);
        float* wide = wide_.data();
        const std::size_t ldw = wide_.size() / max_tokens_;
        // The keyframe encoding depends on the window only: once for every pass.
        float* kpe = kpe_.data();
        gemm(kd_.data(), tokens, 2, kpe0_, wide, ldw);
        prelu(wide, tokens, kpe_hidden_, ldw, kpe_slope_);
        gemm(wide, tokens, ldw, kpe2_, kpe, d);
        for (std::size_t it = 0; it < passes; ++it) {
            float* h = tokens_.data();
            gemm(cur_.data(), tokens, input_, enc0_, wide, ldw);
            prelu(wide, tokens, d, ldw, enc_slope_);
            gemm(wide, tokens, ldw, enc2_, h, d);
            const float* se = step_.data() + it * d;
            for (std::size_t t = 0; t < tokens; ++t)
                for (std::size_t c = 0; c < d; ++c) h[t * d + c] += kpe[t * d + c] + se[c];
            if (schedule_ == mask_schedule::iteration) build_mask(gen, tokens, it, passes);
            for (std::size_t l = 0; l < layers_.size(); ++l) {
                if (schedule_ == mask_schedule::layer) build_mask(gen, tokens, l, layers_.size());
                layers_[l].forward(h, tokens, schedule_ == mask_schedule::none ? nullptr : mask_.data(), tokens, &rel_, scratch_);
            }
            layer_norm(h, tokens, d, d, final_gain_, final_bias_, h, d);
            gemm(h, tokens, d, dec0_, wide, ldw);
            prelu(wide, tokens, d, ldw, dec_slope_);
            // The residual: the pass's input state plus the head's output, for the frames to generate.
            float* y = head_.data();
            gemm(wide, tokens, ldw, dec2_, y, output_);
            for (std::size_t t = 0; t < tokens; ++t) {
                if (!generate_[t]) continue;
                float* state = cur_.data() + t * input_;
                for (std::size_t c = 0; c < output_; ++c) state[c] += y[t * output_ + c];
            }
        }
        for (std::size_t t = 0; t < tokens; ++t)
            std::copy_n(cur_.data() + t * input_, output_, out.data() + t * output_);
    }

private:
    static std::vector<float> slopes(const safetensors& w, const std::string& name, std::size_t channels) {
        const auto& s = w.shape(name);
        if (!(s.size() == 1 && (s[0] == 1 || s[0] == channels)))
            throw error::at_pointer(w.name(), "/" + name + "/shape",
                                    "is " + safetensors::shape_text(s) + ", a PReLU has [1] or [" + std::to_string(channels) + "]");
        const auto v = w.values(name);
        return {v.begin(), v.end()};
    }

    void build_mask(std::span<const unsigned char> gen, std::size_t tokens, std::size_t step, std::size_t steps) {
        central_hidden(gen, step, steps, {hidden_.data(), tokens});
        for (std::size_t j = 0; j < tokens; ++j) mask_[j] = hidden_[j] ? hidden_logit : 0.0f;
        for (std::size_t i = 1; i < tokens; ++i) std::copy_n(mask_.data(), tokens, mask_.data() + i * tokens);
    }

    std::size_t model_ = 0, input_ = 0, output_ = 0, max_tokens_ = 0, heads_ = 1, iterations_ = 1, ffn_ = 0, kpe_hidden_ = 0;
    mask_schedule schedule_ = mask_schedule::iteration;
    packed_matrix enc0_, enc2_, kpe0_, kpe2_, dec0_, dec2_;
    std::vector<float> enc_slope_, kpe_slope_, dec_slope_, step_, final_gain_, final_bias_;
    std::vector<transformer_layer> layers_;
    relative_keys rel_;
    std::vector<float> cur_, kd_, tokens_, kpe_, head_, wide_, mask_, scratch_;
    std::vector<unsigned char> generate_, hidden_;
};

}  // namespace s2m::nn
