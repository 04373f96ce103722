// Exact k-nearest neighbours over sequences: point sets where consecutive points lie close together,
// such as the frames of motion clips stored one clip after another. Generic (it knows nothing of
// motion), but that is the kind of set it is fast on.
//
// Why not a plain KD-tree: matching features have ~45-60 dimensions, where a KD-tree over points
// prunes little and is barely faster than a scan. This index instead:
//   1. Weights the points (scales by sqrt(w): weighted L2 becomes plain L2) and orders the dimensions
//      by decreasing variance, so that bounds and partial distances grow fastest in the first
//      dimensions and most candidates are rejected after the first 8-16 of them. Optionally it also
//      rotates to principal axes (PCA in double; exact up to float rounding, since a rotation keeps
//      distances); on motion features axis-aligned boxes were tighter without the rotation, so it is off
//      by default.
//   2. Bounds runs of 8 consecutive points by a box (Holden's motion matching bounds runs of 16 and 64
//      frames): a run of a smooth sequence is small, so its box is tight. The points keep their order.
//   3. Builds an 8-wide bounding-volume hierarchy over the run boxes (median splits of box centres),
//      stored so that SIMD lanes are the 8 children of a node, or the 8 points of a run: one vector step
//      per dimension bounds 8 children or measures 8 points, abandoned once all 8 exceed the k-th best
//      distance so far.
// The search is depth-first, nearest child first, pruning a subtree when its box bound exceeds the
// k-th best distance found so far. Metric, exclusion and result as in brute_force.hpp; ties go to the
// lower index.
#pragma once

#include <s2m/match/detail/checks.hpp>
#include <s2m/match/detail/pca.hpp>
#include <s2m/match/detail/simd.hpp>
#include <s2m/match/knn_result.hpp>
#include <s2m/match/points.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <span>
#include <vector>

namespace s2m::match {

struct sequence_index_options {
    /// Rotate to principal axes (see above). Off: one rounding of sqrt(w) x per coordinate, nothing more.
    bool principal_axes = false;
    /// Dimensions kept in the hierarchy's boxes (the leading, highest-variance ones; 0 = all). Fewer
    /// give looser bounds in less memory; points always use every dimension.
    std::size_t box_dims = 0;
};

template <std::size_t Dim = dynamic_dim> class sequence_index {
public:
    /// Points per run and children per node: the SIMD width.
    static constexpr std::size_t width = detail::lanes;

    sequence_index() = default;

    /// Builds the index over `points` (copied, so they need not outlive it). `weights`: one per
    /// dimension, finite and >= 0; empty means all ones. Fixed at build time: new weights, new index.
    template <point_source Points>
    explicit sequence_index(const Points& points, std::span<const float> weights = {},
                            sequence_index_options options = {}) {
        constexpr const char* where = "match::sequence_index";
        n_ = points.size();
        dim_ = static_cast<std::size_t>(points.dim());
        detail::check_dim<Dim>(where, dim_);
        detail::check_size(where, n_);
        const auto w = detail::checked_weights(where, weights, dim_);
        for (std::size_t i = 0; i < n_; ++i)
            for (std::size_t d = 0; d < dim_; ++d)
                detail::check_point(where, static_cast<float>(points.coord(i, d)), i, d);
        box_dims_ = options.box_dims == 0 ? dim_ : std::min(options.box_dims, dim_);
        frame_ = detail::principal_axes(points, w, options.principal_axes);
        runs_ = (n_ + width - 1) / width;
        // Runs, dimension-major inside each run: run r, dimension d, lane l at (r * dim + d) * 8 + l.
        points_.assign(runs_ * dim_ * width, 0.0f);
        std::vector<float> x(dim_), y(dim_);
        for (std::size_t i = 0; i < n_; ++i) {
            for (std::size_t d = 0; d < dim_; ++d) x[d] = static_cast<float>(points.coord(i, d));
            frame_.apply(x.data(), y.data());
            float* run = points_.data() + (i / width) * dim_ * width;
            for (std::size_t d = 0; d < dim_; ++d) run[d * width + i % width] = y[d];
        }
        build();
    }

    std::size_t size() const noexcept { return n_; }
    std::size_t dim() const noexcept { return Dim == dynamic_dim ? dim_ : Dim; }
    std::size_t node_count() const noexcept { return children_.size(); }
    /// Bytes held: points, boxes and the tree.
    std::size_t memory_bytes() const noexcept {
        return (points_.size() + boxes_.size()) * sizeof(float) + children_.size() * sizeof(children_[0]) +
               frame_.transform.size() * sizeof(double);
    }

    /// Grows `result` for queries of up to k neighbours, so that they allocate nothing.
    void prepare(knn_result& result, std::size_t k) const {
        result.start(k);
        (void)result.scratch_floats(dim_);
        (void)result.scratch_indices(stack_size());
    }

    /// What a query looked at (for tuning, and the benchmark's counters); accumulates.
    struct query_stats {
        std::size_t nodes = 0, runs = 0;
    };

    /// The k nearest points to `query` (dim() values) that are not excluded, into `result`.
    template <class Excluded = no_exclusion>
    void knn(std::span<const float> query, std::size_t k, knn_result& result, Excluded&& excluded = {},
             query_stats* stats = nullptr) const {
        detail::check_query("match::sequence_index", query.size(), dim_);
        result.start(k);
        if (k == 0 || n_ == 0) return;
        float* q = result.scratch_floats(dim_).data();
        frame_.apply(query.data(), q);
        search(q, result, excluded, result.scratch_indices(stack_size()).data(), stats);
    }

private:
    // A child reference: a node, a run (leaf bit set), or nothing.
    static constexpr std::uint32_t leaf_bit = 0x80000000u, empty = 0xffffffffu;
    using child_refs = std::array<std::uint32_t, width>;

    std::size_t stack_size() const noexcept { return 2 * width * (depth_ + 2); }

    /// Prune when a bound exceeds the k-th distance by more than this relative margin. Bounds and
    /// distances sum the same way and never cross in exact float arithmetic; the margin covers a
    /// compiler fusing one into multiply-adds and not the other.
    static float limit(float worst) noexcept { return worst + worst * 0x1.0p-20f; }

    // --- Build -------------------------------------------------------------------------------------

    void build() {
        children_.clear();
        boxes_.clear();
        depth_ = 0;
        if (runs_ == 0) return;
        const std::size_t dim = dim_;
        run_lo_.assign(runs_ * dim, 0.0f);
        run_hi_.assign(runs_ * dim, 0.0f);
        for (std::size_t r = 0; r < runs_; ++r) {
            const std::size_t count = std::min(width, n_ - r * width);
            const float* run = points_.data() + r * dim * width;
            for (std::size_t d = 0; d < dim; ++d) {
                float lo = run[d * width], hi = lo;
                for (std::size_t l = 1; l < count; ++l) {
                    lo = std::min(lo, run[d * width + l]);
                    hi = std::max(hi, run[d * width + l]);
                }
                run_lo_[r * dim + d] = lo;
                run_hi_[r * dim + d] = hi;
            }
        }
        std::vector<std::uint32_t> items(runs_);
        std::iota(items.begin(), items.end(), 0u);
        build_node(items.data(), items.data() + items.size(), 1);
        run_lo_ = {};
        run_hi_ = {};
    }

    /// Splits [b, e) at the median of the run centres along their widest axis.
    std::uint32_t* split(std::uint32_t* b, std::uint32_t* e) const {
        const std::size_t dim = dim_;
        std::size_t axis = 0;
        float widest = -1.0f;
        for (std::size_t d = 0; d < dim; ++d) {
            float lo = std::numeric_limits<float>::infinity(), hi = -lo;
            for (auto* it = b; it != e; ++it) {
                const float c = run_lo_[*it * dim + d] + run_hi_[*it * dim + d];   // twice the centre
                lo = std::min(lo, c);
                hi = std::max(hi, c);
            }
            if (hi - lo > widest) {
                widest = hi - lo;
                axis = d;
            }
        }
        auto* mid = b + (e - b) / 2;
        std::nth_element(b, mid, e, [&](std::uint32_t x, std::uint32_t y) {
            const float cx = run_lo_[x * dim + axis] + run_hi_[x * dim + axis];
            const float cy = run_lo_[y * dim + axis] + run_hi_[y * dim + axis];
            return cx < cy || (cx == cy && x < y);
        });
        return mid;
    }

    std::uint32_t build_node(std::uint32_t* b, std::uint32_t* e, std::size_t depth) {
        depth_ = std::max(depth_, depth);
        const auto id = static_cast<std::uint32_t>(children_.size());
        children_.push_back({});
        boxes_.resize(boxes_.size() + box_dims_ * 2 * width);
        // Up to 8 groups: single runs when they fit, else three levels of median splits.
        std::array<std::uint32_t*, width + 1> cut{};
        std::size_t groups = 0;
        if (static_cast<std::size_t>(e - b) <= width) {
            groups = static_cast<std::size_t>(e - b);
            for (std::size_t g = 0; g <= groups; ++g) cut[g] = b + g;
        } else {
            cut[0] = b;
            cut[8] = e;
            cut[4] = split(cut[0], cut[8]);
            for (std::size_t s : {2u, 6u}) cut[s] = split(cut[s - 2], cut[s + 2]);
            for (std::size_t s : {1u, 3u, 5u, 7u}) cut[s] = split(cut[s - 1], cut[s + 1]);
            groups = width;
        }
        child_refs refs;
        refs.fill(empty);
        for (std::size_t g = 0; g < groups; ++g) {
            refs[g] = cut[g + 1] - cut[g] == 1 ? (*cut[g] | leaf_bit) : build_node(cut[g], cut[g + 1], depth + 1);
        }
        children_[id] = refs;
        // Boxes of the children: dimension-major, lo for the 8 lanes then hi; empty lanes never match.
        float* box = boxes_.data() + id * box_dims_ * 2 * width;
        for (std::size_t d = 0; d < box_dims_; ++d) {
            for (std::size_t g = 0; g < width; ++g) {
                float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                if (g < groups)
                    for (auto* it = cut[g]; it != cut[g + 1]; ++it) {
                        lo = std::min(lo, run_lo_[*it * dim_ + d]);
                        hi = std::max(hi, run_hi_[*it * dim_ + d]);
                    }
                box[d * 2 * width + g] = lo;
                box[d * 2 * width + width + g] = hi;
            }
        }
        return id;
    }

    // --- Query -------------------------------------------------------------------------------------

    template <class Excluded>
    void search(const float* q, knn_result& result, Excluded& excluded, std::uint32_t* stack,
                query_stats* stats) const {
        std::size_t top = 0;
        auto push = [&](std::uint32_t ref, float bound) {
            stack[top] = ref;
            std::memcpy(&stack[top + 1], &bound, sizeof bound);
            top += 2;
        };
        push(0, 0.0f);
        while (top) {
            top -= 2;
            const std::uint32_t ref = stack[top];
            float bound;
            std::memcpy(&bound, &stack[top + 1], sizeof bound);
            if (bound > limit(result.worst())) continue;
            if (ref & leaf_bit) {
                if (stats) ++stats->runs;
                scan_run(ref & ~leaf_bit, q, result, excluded);
                continue;
            }
            if (stats) ++stats->nodes;
            // Bounds of the 8 children, then the ones still in the running, farthest pushed first.
            alignas(32) float b[width];
            if (!child_bounds(ref, q, limit(result.worst()), b)) continue;
            const child_refs& refs = children_[ref];
            std::uint32_t order[width];
            std::size_t alive = 0;
            const float lim = limit(result.worst());
            for (std::size_t g = 0; g < width; ++g) {
                if (refs[g] == empty || b[g] > lim) continue;
                std::size_t j = alive++;
                while (j > 0 && b[order[j - 1]] < b[g]) {
                    order[j] = order[j - 1];
                    --j;
                }
                order[j] = static_cast<std::uint32_t>(g);
            }
            for (std::size_t j = 0; j < alive; ++j) push(refs[order[j]], b[order[j]]);
        }
    }

    /// Lower bounds of the squared distance from q to the 8 child boxes of `node`; false when all of
    /// them exceed `lim` (checked every 8 dimensions).
    bool child_bounds(std::uint32_t node, const float* q, float lim, float* out) const noexcept {
        const float* box = boxes_.data() + node * box_dims_ * 2 * width;
        detail::f8 acc, lo, hi, x;
        detail::zero(acc);
        for (std::size_t d = 0; d < box_dims_;) {
            const std::size_t stop = std::min(d + 8, box_dims_);
            for (; d < stop; ++d) {
                detail::load(lo, box + d * 2 * width);
                detail::load(hi, box + d * 2 * width + width);
                detail::broadcast(x, q[d]);
                detail::add_sq_gap(acc, lo, hi, x);
            }
            if (!detail::any_le(acc, lim)) return false;
        }
        std::memcpy(out, &acc, sizeof(float) * width);
        return true;
    }

    /// Distances from q to the points of run r (dimension by dimension, the 8 points in the lanes),
    /// abandoned once all 8 exceed the k-th best; the ones that do not are offered.
    template <class Excluded>
    void scan_run(std::uint32_t r, const float* q, knn_result& result, Excluded& excluded) const {
        const std::size_t dim = this->dim();
        const float* run = points_.data() + r * dim * width;
        const float lim = result.worst();
        detail::f8 acc, p, x;
        detail::zero(acc);
        for (std::size_t d = 0; d < dim;) {
            const std::size_t stop = std::min(d + 8, dim);
            for (; d < stop; ++d) {
                detail::load(p, run + d * width);
                detail::broadcast(x, q[d]);
                detail::add_sq_diff(acc, p, x);
            }
            if (!detail::any_le(acc, lim)) return;
        }
        const std::size_t base = r * width, count = std::min(width, n_ - base);
        for (std::size_t l = 0; l < count; ++l) {
            const float d2 = detail::lane(acc, static_cast<int>(l));
            if (d2 <= result.worst() && !excluded(static_cast<std::uint32_t>(base + l)))
                result.offer(static_cast<std::uint32_t>(base + l), d2);
        }
    }

    std::size_t n_ = 0, dim_ = 0, box_dims_ = 0, runs_ = 0, depth_ = 0;
    detail::principal_frame frame_;
    std::vector<float> points_;          // runs, dimension-major inside a run (see the constructor)
    std::vector<child_refs> children_;   // per node
    std::vector<float> boxes_;           // per node: per box dimension, 8 lo then 8 hi
    std::vector<float> run_lo_, run_hi_; // build only
};

}  // namespace s2m::match
