// s2m::text_encoder: what text-based motion retrieval needs of a text encoder (the paper's section
// 3.2 picks the top-K1 clips by the cosine similarity of text embeddings). An encoder maps a text to
// a dense vector of fixed dimension, unit length, or all zeros when it knows no word of the text;
// the embedded default is s2m::lexical_encoder (text/lexical_encoder.hpp, WordNet features hashed
// into buckets), and a transformer sentence encoder fits the same concept later.
//
//   std::vector<float> v = s2m::encode(encoder, "strolled along the river");
//   float c = s2m::cosine(v, s2m::encode(encoder, "walk"));
#pragma once

#include <cmath>
#include <concepts>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

namespace s2m {

/// An encoder of texts into dense vectors: `encode` writes dimension() floats into `out` (whose size
/// is dimension()), unit length, or all zero when the text has no word the encoder knows.
template <class E>
concept text_encoder = requires(const E& e, std::string_view text, std::span<float> out) {
    { e.dimension() } -> std::convertible_to<std::size_t>;
    e.encode(text, out);
};

/// Cosine similarity of two vectors of the same size; 0 when either is all zero.
inline float cosine(std::span<const float> a, std::span<const float> b) {
    const std::size_t n = a.size() < b.size() ? a.size() : b.size();
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t i = 0; i < n; ++i) {
        ab += double(a[i]) * double(b[i]);
        aa += double(a[i]) * double(a[i]);
        bb += double(b[i]) * double(b[i]);
    }
    if (aa <= 0 || bb <= 0) return 0.0f;
    return float(ab / std::sqrt(aa * bb));
}

/// encode() into a new vector.
template <text_encoder E>
std::vector<float> encode(const E& encoder, std::string_view text) {
    std::vector<float> out(static_cast<std::size_t>(encoder.dimension()), 0.0f);
    encoder.encode(text, std::span<float>(out));
    return out;
}

}  // namespace s2m
