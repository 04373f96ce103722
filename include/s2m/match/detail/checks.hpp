// Validation shared by the indices' constructors and queries (the edges: inner loops trust their data).
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/match/points.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace s2m::match::detail {

template <std::size_t Dim> void check_dim(const char* where, std::size_t dim) {
    if (dim == 0) throw error(where, "dimension 0");
    if (Dim != dynamic_dim && dim != Dim)
        throw error(where, std::to_string(dim) + "-d points for a " + std::to_string(Dim) + "-d index");
}

inline void check_size(const char* where, std::size_t n) {
    // uint32 indices keep the per-point arrays small; the last value is left free as a sentinel.
    if (n >= std::numeric_limits<std::uint32_t>::max())
        throw error(where, std::to_string(n) + " points, more than an index holds (2^32 - 1)");
}

/// Weights as given, or all ones when empty; each must be finite and >= 0 (a metric).
inline std::vector<float> checked_weights(const char* where, std::span<const float> weights,
                                          std::size_t dim) {
    if (weights.empty()) return std::vector<float>(dim, 1.0f);
    if (weights.size() != dim)
        throw error(where, std::to_string(weights.size()) + " weights for " + std::to_string(dim) +
                               " dimensions");
    for (std::size_t d = 0; d < dim; ++d)
        if (!(weights[d] >= 0.0f) || !std::isfinite(weights[d]))
            throw error(where, "weight " + std::to_string(d) + " is " + std::to_string(weights[d]) +
                                   " (weights must be finite and >= 0)");
    return {weights.begin(), weights.end()};
}

inline void check_point(const char* where, float v, std::size_t i, std::size_t d) {
    if (!std::isfinite(v))
        throw error(where, "point " + std::to_string(i) + ", dimension " + std::to_string(d) +
                               " is not finite");
}

inline void check_query(const char* where, std::size_t got, std::size_t dim) {
    if (got != dim)
        throw error(where, "query of " + std::to_string(got) + " values for " + std::to_string(dim) +
                               " dimensions");
}

}  // namespace s2m::match::detail
