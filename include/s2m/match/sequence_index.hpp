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

#ifndef S2M_TEMP_NOINLINE
#define S2M_TEMP_NOINLINE
#endif
extern int g_rounds; inline int g_rounds_hook() { return g_rounds; }
namespace s2m::match {

struct sequence_index_options {
    /// Rotate to principal axes (see above). Off: one rounding of sqrt(w) x per coordinate, nothing more.
    bool principal_axes = false;
    /// Dimensions kept in the hierarchy's boxes (the leading, highest-variance ones; 0 = all). Fewer
    /// give looser bounds in less memory; points always use every dimension.
    std::size_t box_dims = 0;
    std::size_t consecutive_levels = 0;  // TEMP
    bool quantize = true;  // TEMP
    bool kmeans = false;  // TEMP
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
        consecutive_levels_ = options.consecutive_levels;
        quantize_ = options.quantize;
        kmeans_ = options.kmeans;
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
        float oracle = 0;  // TEMP
        std::size_t node_dims = 0, run_dims = 0, offered = 0;  // TEMP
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
        if (stats && stats->oracle > 0) result.offer(0xfffffff0u, stats->oracle);  // TEMP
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
        // Items: boxes with a reference; first the runs.
        item_lo_.assign(runs_ * dim, 0.0f);
        item_hi_.assign(runs_ * dim, 0.0f);
        item_ref_.resize(runs_);
        for (std::size_t r = 0; r < runs_; ++r) {
            item_ref_[r] = static_cast<std::uint32_t>(r) | leaf_bit;
            const std::size_t count = std::min(width, n_ - r * width);
            const float* run = points_.data() + r * dim * width;
            for (std::size_t d = 0; d < dim; ++d) {
                float lo = run[d * width], hi = lo;
                for (std::size_t l = 1; l < count; ++l) {
                    lo = std::min(lo, run[d * width + l]);
                    hi = std::max(hi, run[d * width + l]);
                }
                item_lo_[r * dim + d] = lo;
                item_hi_[r * dim + d] = hi;
            }
        }
        children_.push_back({});   // the root, filled last
        boxes_.resize(box_dims_ * 2 * width);
        qparams_.clear(); qcodes_.clear();
        qparams_.resize(box_dims_ * 2);
        qcodes_.resize(box_dims_ * 2 * width);
        // Bottom levels: consecutive items grouped in eights (TEMP option).
        for (std::size_t level = 0; level < consecutive_levels_ && item_ref_.size() > width; ++level) {
            const std::size_t m = item_ref_.size(), groups = (m + width - 1) / width;
            std::vector<float> lo(groups * dim), hi(groups * dim);
            std::vector<std::uint32_t> ref(groups);
            std::vector<std::uint32_t> idx(m);
            std::iota(idx.begin(), idx.end(), 0u);
            for (std::size_t g = 0; g < groups; ++g) {
                std::uint32_t* b = idx.data() + g * width;
                std::uint32_t* e = idx.data() + std::min(m, (g + 1) * width);
                ref[g] = e - b == 1 ? item_ref_[*b] : make_node(b, e, 1, lo.data() + g * dim, hi.data() + g * dim, false);
                if (e - b == 1) {
                    std::copy_n(item_lo_.data() + *b * dim, dim, lo.data() + g * dim);
                    std::copy_n(item_hi_.data() + *b * dim, dim, hi.data() + g * dim);
                }
            }
            item_lo_ = std::move(lo);
            item_hi_ = std::move(hi);
            item_ref_ = std::move(ref);
            ++base_depth_;
        }
        std::vector<std::uint32_t> items(item_ref_.size());
        std::iota(items.begin(), items.end(), 0u);
        std::vector<float> lo(dim), hi(dim);
        fill_node(0, items.data(), items.data() + items.size(), 1, lo.data(), hi.data(), true);
        depth_ += base_depth_;
        item_lo_ = {};
        item_hi_ = {};
        item_ref_ = {};
    }

    /// Groups [b, e) into 8 clusters of item centres (k-means, farthest-point start, a few rounds),
    /// reordering the items so that cluster g is [cut[g], cut[g+1]). False when that degenerates.
    bool cluster(std::uint32_t* b, std::uint32_t* e, std::array<std::uint32_t*, width + 1>& cut) const {
        const std::size_t dim = dim_, m = static_cast<std::size_t>(e - b);
        auto centre = [&](std::uint32_t it, std::size_t d) { return 0.5f * (item_lo_[it * dim + d] + item_hi_[it * dim + d]); };
        std::vector<float> c(width * dim);
        std::vector<float> dmin(m, std::numeric_limits<float>::infinity());
        std::vector<std::uint8_t> label(m);
        auto dist = [&](std::uint32_t it, std::size_t g) {
            float s2 = 0.0f;
            for (std::size_t d = 0; d < dim; ++d) { const float x = centre(it, d) - c[g * dim + d]; s2 += x * x; }
            return s2;
        };
        // Farthest-point start from the first item.
        std::size_t pick = 0;
        for (std::size_t g = 0; g < width; ++g) {
            for (std::size_t d = 0; d < dim; ++d) c[g * dim + d] = centre(b[pick], d);
            float far = -1.0f;
            for (std::size_t i = 0; i < m; ++i) {
                dmin[i] = std::min(dmin[i], dist(b[i], g));
                if (dmin[i] > far) { far = dmin[i]; pick = i; }
            }
        }
        std::vector<double> sum(width * dim);
        std::vector<std::size_t> count(width);
        for (int round = 0; round < kmeans_rounds_; ++round) {
            std::fill(sum.begin(), sum.end(), 0.0);
            std::fill(count.begin(), count.end(), 0);
            for (std::size_t i = 0; i < m; ++i) {
                std::size_t best = 0;
                float bd = std::numeric_limits<float>::infinity();
                for (std::size_t g = 0; g < width; ++g) { const float x = dist(b[i], g); if (x < bd) { bd = x; best = g; } }
                label[i] = static_cast<std::uint8_t>(best);
                ++count[best];
                for (std::size_t d = 0; d < dim; ++d) sum[best * dim + d] += centre(b[i], d);
            }
            for (std::size_t g = 0; g < width; ++g)
                if (count[g])
                    for (std::size_t d = 0; d < dim; ++d) c[g * dim + d] = static_cast<float>(sum[g * dim + d] / static_cast<double>(count[g]));
        }
        for (std::size_t g = 0; g < width; ++g) if (count[g] == 0 || count[g] > m * 9 / 10) return false;
        std::vector<std::uint32_t> tmp(b, e);
        std::size_t at = 0;
        for (std::size_t g = 0; g < width; ++g) {
            cut[g] = b + at;
            for (std::size_t i = 0; i < m; ++i) if (label[i] == g) b[at++] = tmp[i];
        }
        cut[width] = e;
        return true;
    }

    /// Splits [b, e) at the median of the item centres along their widest axis.
    std::uint32_t* split(std::uint32_t* b, std::uint32_t* e) const {
        const std::size_t dim = dim_;
        std::size_t axis = 0;
        float widest = -1.0f;
        for (std::size_t d = 0; d < dim; ++d) {
            float lo = std::numeric_limits<float>::infinity(), hi = -lo;
            for (auto* it = b; it != e; ++it) {
                const float c = item_lo_[*it * dim + d] + item_hi_[*it * dim + d];   // twice the centre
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
            const float cx = item_lo_[x * dim + axis] + item_hi_[x * dim + axis];
            const float cy = item_lo_[y * dim + axis] + item_hi_[y * dim + axis];
            return cx < cy || (cx == cy && x < y);
        });
        return mid;
    }

    std::uint32_t make_node(std::uint32_t* b, std::uint32_t* e, std::size_t depth, float* lo, float* hi,
                            bool recurse) {
        const auto id = static_cast<std::uint32_t>(children_.size());
        children_.push_back({});
        boxes_.resize(boxes_.size() + box_dims_ * 2 * width);
        qparams_.resize(qparams_.size() + box_dims_ * 2);
        qcodes_.resize(qcodes_.size() + box_dims_ * 2 * width);
        fill_node(id, b, e, depth, lo, hi, recurse);
        return id;
    }

    /// Node `id` over items [b, e): up to 8 children, single items when they fit, else three levels of
    /// median splits (recursing when `recurse`). Its own box goes to lo/hi.
    void fill_node(std::uint32_t id, std::uint32_t* b, std::uint32_t* e, std::size_t depth, float* lo,
                   float* hi, bool recurse) {
        depth_ = std::max(depth_, depth);
        const std::size_t dim = dim_;
        std::array<std::uint32_t*, width + 1> cut{};
        std::size_t groups = 0;
        if (static_cast<std::size_t>(e - b) <= width || !recurse) {
            groups = static_cast<std::size_t>(e - b);
            for (std::size_t g = 0; g <= groups; ++g) cut[g] = b + g;
        } else if (kmeans_ && cluster(b, e, cut)) {
            groups = width;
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
        std::vector<float> glo(groups * dim), ghi(groups * dim);
        for (std::size_t g = 0; g < groups; ++g) {
            if (cut[g + 1] - cut[g] == 1) {
                refs[g] = item_ref_[*cut[g]];
                std::copy_n(item_lo_.data() + *cut[g] * dim, dim, glo.data() + g * dim);
                std::copy_n(item_hi_.data() + *cut[g] * dim, dim, ghi.data() + g * dim);
            } else {
                refs[g] = make_node(cut[g], cut[g + 1], depth + 1, glo.data() + g * dim, ghi.data() + g * dim, true);
            }
        }
        children_[id] = refs;
        float* box = boxes_.data() + id * box_dims_ * 2 * width;
        for (std::size_t d = 0; d < dim; ++d) {
            lo[d] = std::numeric_limits<float>::infinity();
            hi[d] = -lo[d];
            for (std::size_t g = 0; g < width; ++g) {
                const float l = g < groups ? glo[g * dim + d] : std::numeric_limits<float>::infinity();
                const float h = g < groups ? ghi[g * dim + d] : -std::numeric_limits<float>::infinity();
                lo[d] = std::min(lo[d], l);
                hi[d] = std::max(hi[d], h);
                if (d < box_dims_) {
                    box[d * 2 * width + g] = l;
                    box[d * 2 * width + width + g] = h;
                }
            }
            if (d < box_dims_)
                quantize_dim(lo[d], hi[d], glo.data() + d, ghi.data() + d, dim, groups,
                             qparams_.data() + (id * box_dims_ + d) * 2,
                             qcodes_.data() + (id * box_dims_ + d) * 2 * width);
        }
    }

    /// Byte codes for the children's [lo, hi] within the node's [L, H] on one dimension, rounded
    /// outwards: at query time base + code * scale (in float, fused or not) is <= every child's lo and
    /// >= its hi, so the bound stays a lower bound. `margin` covers the float evaluation (a few ulps).
    static void quantize_dim(float L, float H, const float* clo, const float* chi, std::size_t stride,
                             std::size_t groups, float* params, std::uint8_t* codes) {
        const double margin = 0x1.0p-21 * (std::fabs(static_cast<double>(L)) + std::fabs(static_cast<double>(H)));
        float scale = static_cast<float>((static_cast<double>(H) - L + 2.0 * margin) / 255.0);
        while (static_cast<double>(L) + 255.0 * scale - margin < H) scale = std::nextafter(scale, std::numeric_limits<float>::infinity());
        params[0] = L;
        params[1] = scale;
        for (std::size_t g = 0; g < width; ++g) {
            if (g >= groups) {
                codes[g] = 255;
                codes[width + g] = 0;
                continue;
            }
            const double l = clo[g * stride], h = chi[g * stride];
            int cl = static_cast<int>(std::floor((l - L) / scale));
            cl = std::clamp(cl, 0, 255);
            while (cl > 0 && static_cast<double>(L) + cl * static_cast<double>(scale) + margin > l) --cl;
            int ch = static_cast<int>(std::ceil((h - L) / scale));
            ch = std::clamp(ch, 0, 255);
            while (ch < 255 && static_cast<double>(L) + ch * static_cast<double>(scale) - margin < h) ++ch;
            codes[g] = static_cast<std::uint8_t>(cl);
            codes[width + g] = static_cast<std::uint8_t>(ch);
        }
    }

    // --- Query -------------------------------------------------------------------------------------

    template <class Excluded>
    void search(const float* q, knn_result& result, Excluded& excluded, std::uint32_t* stack,
                query_stats* stats) const {
        if (best_first_) { search_heap(q, result, excluded, stats); return; }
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
                scan_run(ref & ~leaf_bit, q, result, excluded, stats);
                continue;
            }
            if (stats) ++stats->nodes;
            // Bounds of the 8 children, then the ones still in the running, farthest pushed first.
            alignas(32) float b[width];
            if (!child_bounds(ref, q, limit(result.worst()), b, stats)) continue;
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
            for (std::size_t j = 0; j < alive; ++j) {
                const std::uint32_t c = refs[order[j]];
                if (prefetch_lines_) {
                if (c & leaf_bit)
                    detail::prefetch(points_.data() + (c & ~leaf_bit) * dim_ * width, prefetch_lines_ * 64);
                else if (quantize_) {
                    detail::prefetch(qcodes_.data() + c * box_dims_ * 2 * width, prefetch_lines_ * 64);
                    detail::prefetch(qparams_.data() + c * box_dims_ * 2, prefetch_lines_ * 32);
                } else
                    detail::prefetch(boxes_.data() + c * box_dims_ * 2 * width, prefetch_lines_ * 64);
                }
                push(c, b[order[j]]);
            }
        }
    }

    template <class Excluded>
    void search_heap(const float* q, knn_result& result, Excluded& excluded, query_stats* stats) const {
        thread_local std::vector<std::uint64_t> heap;
        heap.clear();
        auto key = [](float bound, std::uint32_t ref) { std::uint32_t bits; std::memcpy(&bits, &bound, 4); return (std::uint64_t(bits) << 32) | ref; };
        auto cmp = std::greater<std::uint64_t>();
        heap.push_back(key(0.0f, 0));
        while (!heap.empty()) {
            std::pop_heap(heap.begin(), heap.end(), cmp);
            const std::uint64_t top = heap.back();
            heap.pop_back();
            const std::uint32_t ref = static_cast<std::uint32_t>(top);
            const std::uint32_t bits = static_cast<std::uint32_t>(top >> 32);
            float bound; std::memcpy(&bound, &bits, 4);
            if (bound > limit(result.worst())) break;
            if (ref & leaf_bit) {
                if (stats) ++stats->runs;
                scan_run(ref & ~leaf_bit, q, result, excluded, stats);
                continue;
            }
            if (stats) ++stats->nodes;
            alignas(32) float b[width];
            if (!child_bounds(ref, q, limit(result.worst()), b, stats)) continue;
            const child_refs& refs = children_[ref];
            const float lim = limit(result.worst());
            for (std::size_t g = 0; g < width; ++g) {
                if (refs[g] == empty || b[g] > lim) continue;
                const std::uint32_t c = refs[g];
                if (prefetch_lines_) {
                    if (c & leaf_bit) detail::prefetch(points_.data() + (c & ~leaf_bit) * dim_ * width, prefetch_lines_ * 64);
                    else { detail::prefetch(qcodes_.data() + c * box_dims_ * 2 * width, prefetch_lines_ * 64); detail::prefetch(qparams_.data() + c * box_dims_ * 2, prefetch_lines_ * 32); }
                }
                heap.push_back(key(b[g], c));
                std::push_heap(heap.begin(), heap.end(), cmp);
            }
        }
    }

    /// Lower bounds of the squared distance from q to the 8 child boxes of `node`; false when all of
    /// them exceed `lim` (checked every 8 dimensions).
    S2M_TEMP_NOINLINE bool child_bounds(std::uint32_t node, const float* q, float lim, float* out, query_stats* stats) const noexcept {
        const float* box = boxes_.data() + node * box_dims_ * 2 * width;
        const float* qp = qparams_.data() + node * box_dims_ * 2;
        const std::uint8_t* qc = qcodes_.data() + node * box_dims_ * 2 * width;
        detail::f8 acc, lo, hi, x;
        detail::zero(acc);
        for (std::size_t d = 0; d < box_dims_;) {
            const std::size_t stop = std::min(d + 8, box_dims_);
            for (; d < stop; ++d) {
                if (quantize_) {
                    detail::dequantize(lo, qc + d * 2 * width, qp[2 * d], qp[2 * d + 1]);
                    detail::dequantize(hi, qc + d * 2 * width + width, qp[2 * d], qp[2 * d + 1]);
                } else {
                detail::load(lo, box + d * 2 * width);
                detail::load(hi, box + d * 2 * width + width);
                }
                detail::broadcast(x, q[d]);
                detail::add_sq_gap(acc, lo, hi, x);
            }
            if (stats) stats->node_dims += 8;
            if (!detail::any_le(acc, lim)) return false;
        }
        std::memcpy(out, &acc, sizeof(float) * width);
        return true;
    }

    /// Distances from q to the points of run r (dimension by dimension, the 8 points in the lanes),
    /// abandoned once all 8 exceed the k-th best; the ones that do not are offered.
    template <class Excluded>
    S2M_TEMP_NOINLINE void scan_run(std::uint32_t r, const float* q, knn_result& result, Excluded& excluded, query_stats* stats) const {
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
            if (stats) stats->run_dims += 8;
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
    std::vector<float> item_lo_, item_hi_;   // build only
    std::vector<std::uint32_t> item_ref_;
    std::size_t base_depth_ = 0;
    std::vector<float> qparams_;          // per node, per box dimension: base, scale
    std::vector<std::uint8_t> qcodes_;    // per node, per box dimension: 8 lo codes, 8 hi codes
public: bool best_first_ = false; bool kmeans_ = false; int kmeans_rounds_ = g_rounds_hook(); std::size_t prefetch_lines_ = 0; std::size_t consecutive_levels_ = 0;  bool quantize_ = true; // TEMP
};

}  // namespace s2m::match
