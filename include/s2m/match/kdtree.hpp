// kdtree: a generic exact k-nearest-neighbour KD-tree over any point set (nanoflann's design).
//
// Good in low and moderate dimensions; in ~45 dimensions a KD-tree prunes little (see box_tree.hpp,
// the matcher's index there). Build: points scaled by sqrt(w) (weighted L2 becomes plain L2) and copied
// in tree order, padded to blocks of 8 floats; splits at the median of the widest dimension; leaves of
// `leaf_size` points. Query: depth-first, nearer child first; the distance from the query to a cell is
// kept incrementally per dimension (Arya and Mount), in double so that rounding cannot push a cell's
// bound above a point inside it; leaf points are measured 8 dimensions at a time and abandoned once
// past the k-th best. Metric, exclusion and result as in brute_force.hpp; ties go to the lower index.
#pragma once

#include <s2m/match/detail/checks.hpp>
#include <s2m/match/detail/simd.hpp>
#include <s2m/match/knn_result.hpp>
#include <s2m/match/points.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

namespace s2m::match {

struct kdtree_options {
    std::size_t leaf_size = 16;   // points per leaf, at most
};

template <std::size_t Dim = dynamic_dim> class kdtree {
    static constexpr std::size_t fixed_blocks = Dim == dynamic_dim ? 0 : detail::padded_dim(Dim) / detail::lanes;

public:
    kdtree() = default;

    /// Builds the tree over `points` (copied: they need not outlive it). `weights`: one per dimension,
    /// finite and >= 0; empty means all ones. Fixed at build time: new weights, new tree.
    template <point_source Points>
    explicit kdtree(const Points& points, std::span<const float> weights = {}, kdtree_options options = {}) {
        constexpr const char* where = "match::kdtree";
        n_ = points.size();
        dim_ = static_cast<std::size_t>(points.dim());
        detail::check_dim<Dim>(where, dim_);
        detail::check_size(where, n_);
        if (options.leaf_size == 0) throw error(where, "leaf size 0");
        const auto w = detail::checked_weights(where, weights, dim_);
        stride_ = detail::padded_dim(dim_);
        leaf_size_ = options.leaf_size;
        sw_.resize(dim_);
        for (std::size_t d = 0; d < dim_; ++d) sw_[d] = std::sqrt(w[d]);
        // Scaled points in input order, then reordered into tree order once the tree is built.
        std::vector<float> scaled(n_ * stride_, 0.0f);
        for (std::size_t i = 0; i < n_; ++i)
            for (std::size_t d = 0; d < dim_; ++d) {
                const auto v = static_cast<float>(points.coord(i, d));
                detail::check_point(where, v, i, d);
                scaled[i * stride_ + d] = sw_[d] * v;
            }
        index_.resize(n_);
        std::iota(index_.begin(), index_.end(), 0u);
        if (n_ == 0) return;
        root_lo_.assign(dim_, 0.0f);
        root_hi_.assign(dim_, 0.0f);
        extent(scaled, 0, n_, root_lo_.data(), root_hi_.data());
        nodes_.reserve(2 * (n_ / leaf_size_ + 1));
        build(scaled, 0, n_, root_lo_, root_hi_, 1);
        points_.resize(n_ * stride_);
        for (std::size_t i = 0; i < n_; ++i)
            std::copy_n(scaled.data() + std::size_t{index_[i]} * stride_, stride_, points_.data() + i * stride_);
    }

    std::size_t size() const noexcept { return n_; }
    std::size_t dim() const noexcept { return Dim == dynamic_dim ? dim_ : Dim; }
    std::size_t node_count() const noexcept { return nodes_.size(); }

    /// Grows `result` for queries of up to k neighbours, so that they allocate nothing.
    void prepare(knn_result& result, std::size_t k) const {
        result.start(k);
        (void)result.scratch_floats(stride_);
        (void)result.scratch_doubles(dim_);
    }

    /// The k nearest points to `query` (dim() values) that are not excluded, into `result`.
    template <class Excluded = no_exclusion>
    void knn(std::span<const float> query, std::size_t k, knn_result& result, Excluded&& excluded = {}) const {
        detail::check_query("match::kdtree", query.size(), dim_);
        result.start(k);
        if (k == 0 || n_ == 0) return;
        // Scratch: the scaled, padded query, and the squared offset of the cell per dimension.
        float* q = result.scratch_floats(stride_).data();
        double* offsets = result.scratch_doubles(dim_).data();
        std::fill(q, q + stride_, 0.0f);
        double rd = 0.0;
        for (std::size_t d = 0; d < dim_; ++d) {
            q[d] = sw_[d] * query[d];
            const double gap = q[d] < root_lo_[d] ? static_cast<double>(root_lo_[d]) - q[d]
                               : q[d] > root_hi_[d] ? static_cast<double>(q[d]) - root_hi_[d]
                                                    : 0.0;
            offsets[d] = gap * gap;
            rd += offsets[d];
        }
        search(0, rd, q, offsets, result, excluded);
    }

private:
    struct node {
        std::uint32_t begin, end;   // leaf: points [begin, end) in tree order
        std::uint32_t right;        // internal: the right child (the left one is the next node); 0 = leaf
        std::uint32_t axis;
        float left_max, right_min;  // internal: the children's extents along the axis
    };

    /// Prune when a cell's bound exceeds the k-th distance by more than this relative margin: the bound
    /// is exact (double), a point's float distance may fall short of its exact value by a few units in
    /// the last place times the dimension.
    static float limit(float worst) noexcept { return worst + worst * 0x1.0p-16f; }

    void extent(const std::vector<float>& pts, std::size_t b, std::size_t e, float* lo, float* hi) const {
        for (std::size_t d = 0; d < dim_; ++d) {
            lo[d] = std::numeric_limits<float>::infinity();
            hi[d] = -lo[d];
        }
        for (std::size_t i = b; i < e; ++i) {
            const float* p = pts.data() + std::size_t{index_[i]} * stride_;
            for (std::size_t d = 0; d < dim_; ++d) {
                lo[d] = std::min(lo[d], p[d]);
                hi[d] = std::max(hi[d], p[d]);
            }
        }
    }

    void build(const std::vector<float>& pts, std::size_t b, std::size_t e, const std::vector<float>& lo,
               const std::vector<float>& hi, std::size_t depth) {
        depth_ = std::max(depth_, depth);
        const auto id = nodes_.size();
        nodes_.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(e), 0, 0, 0.0f, 0.0f});
        if (e - b <= leaf_size_) return;
        std::size_t axis = 0;
        for (std::size_t d = 1; d < dim_; ++d)
            if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
        const std::size_t mid = b + (e - b) / 2;
        auto coord = [&](std::uint32_t i) { return pts[std::size_t{i} * stride_ + axis]; };
        // Ties by index: equal coordinates still split evenly, so the depth stays logarithmic.
        std::nth_element(index_.begin() + static_cast<std::ptrdiff_t>(b), index_.begin() + static_cast<std::ptrdiff_t>(mid),
                         index_.begin() + static_cast<std::ptrdiff_t>(e), [&](std::uint32_t x, std::uint32_t y) {
                             return coord(x) < coord(y) || (coord(x) == coord(y) && x < y);
                         });
        std::vector<float> llo(dim_), lhi(dim_), rlo(dim_), rhi(dim_);
        extent(pts, b, mid, llo.data(), lhi.data());
        extent(pts, mid, e, rlo.data(), rhi.data());
        build(pts, b, mid, llo, lhi, depth + 1);
        const auto right = static_cast<std::uint32_t>(nodes_.size());
        build(pts, mid, e, rlo, rhi, depth + 1);
        nodes_[id].right = right;
        nodes_[id].axis = static_cast<std::uint32_t>(axis);
        nodes_[id].left_max = lhi[axis];
        nodes_[id].right_min = rlo[axis];
    }

    detail::block_count<fixed_blocks> blocks() const noexcept {
        return detail::block_count<fixed_blocks>(stride_ / detail::lanes);
    }

    template <class Excluded>
    void search(std::uint32_t id, double rd, const float* q, double* offsets, knn_result& result,
                Excluded& excluded) const {
        const node& nd = nodes_[id];
        if (nd.right == 0) {
            for (std::uint32_t i = nd.begin; i < nd.end; ++i) {
                const float worst = result.worst();
                const float d2 = detail::distance2_until(points_.data() + std::size_t{i} * stride_, q, blocks(), worst);
                if (d2 <= worst && !excluded(index_[i])) result.offer(index_[i], d2);
            }
            return;
        }
        const std::size_t axis = nd.axis;
        const double x = q[axis];
        const double to_left = x - nd.left_max, to_right = x - nd.right_min;
        // Nearer child first; then the other one if the bound, with this axis' offset replaced by the
        // gap to that child's side, still allows a point within the k-th best.
        const bool left_first = to_left + to_right < 0.0;
        const std::uint32_t first = left_first ? id + 1 : nd.right, second = left_first ? nd.right : id + 1;
        const double cut = left_first ? to_right * to_right : to_left * to_left;
        search(first, rd, q, offsets, result, excluded);
        const double saved = offsets[axis];
        // The gap only grows on the far side (the query is on the near side of both extents).
        const double rd_far = rd + std::max(0.0, cut - saved);
        if (rd_far <= static_cast<double>(limit(result.worst()))) {
            offsets[axis] = std::max(cut, saved);
            search(second, rd_far, q, offsets, result, excluded);
            offsets[axis] = saved;
        }
    }

    std::size_t n_ = 0, dim_ = 0, stride_ = 0, leaf_size_ = 16, depth_ = 0;
    std::vector<float> sw_;                 // sqrt of the weights
    std::vector<float> points_;             // scaled, tree order, stride_ floats per point
    std::vector<std::uint32_t> index_;      // tree order -> input index
    std::vector<node> nodes_;
    std::vector<float> root_lo_, root_hi_;  // the root's box (scaled)
};

}  // namespace s2m::match
