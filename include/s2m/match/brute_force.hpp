// Exact k-nearest neighbours by scanning every point: the reference for the indices' tests and the
// baseline of their benchmark, so it is made as fast as a plain scan gets. One thread, float32, the
// caller's rows read in place (nothing is copied), eight dimensions per SIMD step (detail/simd.hpp).
// With AVX a scan of 380k x 45 floats runs at ~35 GB/s here, near what one core can read.
//
// Metric: weighted squared L2, sum_d w_d (q_d - p_d)^2. Ties go to the lower index. Excluded points
// (the predicate says true) are never returned; the predicate is asked only about points close enough
// to enter the result, in no particular order, so it must be a pure function of the index.
#pragma once

#include <s2m/match/detail/checks.hpp>
#include <s2m/match/detail/simd.hpp>
#include <s2m/match/knn_result.hpp>
#include <s2m/match/points.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace s2m::match {

template <std::size_t Dim = dynamic_dim> class brute_force {
public:
    brute_force() = default;
    /// `points` must outlive the index (it is read in place). `weights`: one per dimension, >= 0;
    /// empty means all ones.
    explicit brute_force(dense_points<Dim> points, std::span<const float> weights = {})
        : points_(points) {
        constexpr const char* where = "match::brute_force";
        if (points.size() == 0 && points.dim() == 0) return;   // an empty default view
        detail::check_dim<Dim>(where, points.dim());
        detail::check_size(where, points.size());
        const std::size_t dim = points.dim();
        const auto w = detail::checked_weights(where, weights, dim);
        // Full blocks of eight, then one last block of the final eight dimensions (overlapping the
        // previous block, so reads stay inside the row) whose already-counted lanes weigh zero.
        full_ = dim / detail::lanes;
        weights_.assign((full_ + 1) * detail::lanes, 0.0f);
        for (std::size_t d = 0; d < full_ * detail::lanes; ++d) weights_[d] = w[d];
        tail_ = dim % detail::lanes != 0 && dim >= detail::lanes;
        for (std::size_t d = full_ * detail::lanes; d < dim; ++d)
            weights_[full_ * detail::lanes + (d + detail::lanes - dim)] = w[d];
        scalar_tail_ = dim < detail::lanes ? w : std::vector<float>{};
    }

    std::size_t size() const noexcept { return points_.size(); }
    std::size_t dim() const noexcept { return points_.dim(); }

    /// Grows `result` for queries of up to k neighbours, so that they allocate nothing.
    void prepare(knn_result& result, std::size_t k) const { result.start(k); }

    /// The k nearest points to `query` (dim() values) that are not excluded, into `result`.
    template <class Excluded = no_exclusion>
    void knn(std::span<const float> query, std::size_t k, knn_result& result,
             Excluded&& excluded = {}) const {
        detail::check_query("match::brute_force", query.size(), dim());
        result.start(k);
        if (k == 0 || size() == 0) return;
        const std::size_t dim = this->dim(), n = size();
        const float* q = query.data();
        const float* w = weights_.data();
        const float* tail_q = q + dim - detail::lanes;   // used only when tail_
        const float* tail_w = w + full_ * detail::lanes;
        detail::f8 acc, x, y, ww;
        for (std::size_t i = 0; i < n; ++i) {
            const float* p = points_.row(i);
            float d2;
            if (!scalar_tail_.empty()) {   // fewer than eight dimensions
                d2 = 0.0f;
                for (std::size_t d = 0; d < dim; ++d) d2 += scalar_tail_[d] * (p[d] - q[d]) * (p[d] - q[d]);
            } else {
                detail::zero(acc);
                for (std::size_t b = 0; b < blocks(); ++b) {
                    detail::load(x, p + b * detail::lanes);
                    detail::load(y, q + b * detail::lanes);
                    detail::load(ww, w + b * detail::lanes);
                    detail::add_weighted_sq_diff(acc, x, y, ww);
                }
                if (tail_) {
                    detail::load(x, p + dim - detail::lanes);
                    detail::load(y, tail_q);
                    detail::load(ww, tail_w);
                    detail::add_weighted_sq_diff(acc, x, y, ww);
                }
                d2 = detail::hsum(acc);
            }
            if (d2 <= result.worst() && !excluded(static_cast<std::uint32_t>(i)))
                result.offer(static_cast<std::uint32_t>(i), d2);
        }
    }

private:
    std::size_t blocks() const noexcept {
        if constexpr (Dim != dynamic_dim) return Dim / detail::lanes;
        else return full_;
    }

    dense_points<Dim> points_;
    std::vector<float> weights_;       // full blocks, then the masked last block
    std::vector<float> scalar_tail_;   // the weights when dim < 8
    std::size_t full_ = 0;
    bool tail_ = false;
};

}  // namespace s2m::match
