// box_tree: exact k-nearest neighbours for high-dimensional sets (45-60 dimensions, ~10^5-10^6 points),
// the motion matcher's index. Generic: it knows nothing of motion.
//
// Why not a plain KD-tree: in ~45 dimensions a KD-tree's cells are wide slabs that a query's ball
// crosses almost everywhere, so it prunes little and is barely faster than a scan. This index:
//   1. Scales by sqrt(w) (weighted L2 becomes plain L2) and orders the dimensions by decreasing variance,
//      so bounds and partial distances grow fastest in the first dimensions. Optionally it rotates to
//      principal axes first (PCA in double; exact up to float rounding, since a rotation keeps
//      distances); measured on motion features, axis-aligned boxes were tighter without it, so it is off.
//   2. Clusters the points top-down, 8 k-means clusters per level (centres from a sample), down to leaves
//      of at most 8 points, and bounds every cluster by its box. Clusters of points that are close in
//      every dimension give tight boxes. (Leaves over runs of 8 consecutive frames, as in Holden's
//      motion matching, were opened 2-9x more often and made queries 2-4x slower on the same data.)
//   3. Lays nodes out for SIMD: the 8 lanes are a node's 8 child boxes, or a leaf's 8 points, and one
//      vector step per dimension bounds 8 children or measures 8 points, abandoned once all 8 exceed
//      the k-th best distance. Child boxes are stored as bytes (quantised outwards within the node's
//      box, so bounds stay lower bounds): a node is 2.6x smaller than with float boxes.
// The search is best-first: a priority queue of boxes by lower bound, the nearest opened next, ending
// when the nearest left exceeds the k-th best distance so far. The bound is a true lower bound, so the
// result is exact; best-first opens only boxes nearer than the answer's k-th distance (plus those seen
// before it was found), and on the Bandai features opened 2.8x fewer nodes and 6x fewer leaves than a
// depth-first, nearest-child-first search (2x faster). Distances are computed in
// the index's own (scaled, reordered) frame: they match a direct computation to float rounding.
// Metric, exclusion and result as in brute_force.hpp; ties go to the lower index.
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
#include <utility>
#include <vector>

namespace s2m::match {

struct box_tree_options {
    /// Rotate to principal axes before clustering (see above).
    bool principal_axes = false;
    /// k-means per node: Lloyd rounds and starts (the best start is kept) on a sample of this many
    /// points. More cost build time; these were the best trade measured on motion features.
    int kmeans_rounds = 4;
    int kmeans_starts = 4;
    std::size_t kmeans_sample = 1024;
    /// Seed of the k-means starts: the tree (not the result) depends on it.
    std::uint64_t seed = 0x5eed;
};

template <std::size_t Dim = dynamic_dim> class box_tree {
public:
    /// Children per node and points per leaf: the SIMD width.
    static constexpr std::size_t width = detail::lanes;

    box_tree() = default;

    /// Builds the index over `points` (copied: they need not outlive it). `weights`: one per dimension,
    /// finite and >= 0; empty means all ones. Fixed at build time: new weights, new index.
    template <point_source Points>
    explicit box_tree(const Points& points, std::span<const float> weights = {}, box_tree_options options = {})
        : options_(options) {
        constexpr const char* where = "match::box_tree";
        n_ = points.size();
        dim_ = static_cast<std::size_t>(points.dim());
        detail::check_dim<Dim>(where, dim_);
        detail::check_size(where, n_);
        const auto w = detail::checked_weights(where, weights, dim_);
        for (std::size_t i = 0; i < n_; ++i)
            for (std::size_t d = 0; d < dim_; ++d)
                detail::check_point(where, static_cast<float>(points.coord(i, d)), i, d);
        frame_ = detail::principal_axes(points, w, options.principal_axes);
        node_bytes_ = 4 * width + 8 * dim_ + 2 * width * dim_;   // refs, (base, scale) and 16 codes per dimension
        leaf_bytes_ = 4 * width + 4 * width * dim_;              // lane indices, coordinates by dimension
        if (n_ == 0) return;
        // The transformed points, row-major, for the build.
        y_.resize(n_ * dim_);
        std::vector<float> x(dim_);
        for (std::size_t i = 0; i < n_; ++i) {
            for (std::size_t d = 0; d < dim_; ++d) x[d] = static_cast<float>(points.coord(i, d));
            frame_.apply(x.data(), y_.data() + i * dim_);
        }
        std::vector<std::uint32_t> items(n_);
        std::iota(items.begin(), items.end(), 0u);
        std::vector<float> lo(dim_), hi(dim_);
        detail_rng_ = options.seed;
        root_ = build(items.data(), items.data() + n_, 1, lo.data(), hi.data());
        y_ = {};
        y_.shrink_to_fit();
    }

    std::size_t size() const noexcept { return n_; }
    std::size_t dim() const noexcept { return Dim == dynamic_dim ? dim_ : Dim; }
    std::size_t node_count() const noexcept { return node_bytes_ ? nodes_.size() / node_bytes_ : 0; }
    std::size_t leaf_count() const noexcept { return leaf_bytes_ ? leaves_.size() / leaf_bytes_ : 0; }
    std::size_t depth() const noexcept { return depth_; }
    /// Bytes held by the tree (nodes and leaves).
    std::size_t memory_bytes() const noexcept { return nodes_.size() + leaves_.size(); }

    /// Grows `result` for queries of up to k neighbours, so that they allocate nothing.
    void prepare(knn_result& result, std::size_t k) const {
        result.start(k);
        (void)result.scratch_floats(dim_);
        (void)result.scratch_keys(queue_size());
    }

    /// What queries looked at (for tuning and the benchmark's counters); accumulates.
    struct query_stats {
        std::size_t nodes = 0, leaves = 0;
    };

    /// The k nearest points to `query` (dim() values) that are not excluded, into `result`.
    template <class Excluded = no_exclusion>
    void knn(std::span<const float> query, std::size_t k, knn_result& result, Excluded&& excluded = {},
             query_stats* stats = nullptr) const {
        detail::check_query("match::box_tree", query.size(), dim_);
        result.start(k);
        if (k == 0 || n_ == 0) return;
        float* q = result.scratch_floats(dim_).data();
        frame_.apply(query.data(), q);
        search(q, result, excluded, result.scratch_keys(queue_size()).data(), stats);
    }

private:
    // A reference to a child: a node number, or a leaf number with the leaf bit set; or nothing.
    static constexpr std::uint32_t leaf_bit = 0x80000000u, empty = 0xffffffffu;

    /// Every node and leaf enters the queue at most once.
    std::size_t queue_size() const noexcept { return node_count() + leaf_count() + 1; }

    /// Prune when a bound exceeds the k-th distance by more than this relative margin. Bounds and
    /// distances sum the same way and in exact float arithmetic never cross; the margin covers a compiler
    /// fusing one into multiply-adds and not the other.
    static float limit(float worst) noexcept { return worst + worst * 0x1.0p-20f; }

    // --- Build -------------------------------------------------------------------------------------

    const float* row(std::uint32_t i) const noexcept { return y_.data() + std::size_t{i} * dim_; }

    std::uint64_t next_random() noexcept {   // splitmix64
        std::uint64_t z = (detail_rng_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }

    /// The subtree over items [b, e): a leaf when they fit, else a node over up to 8 clusters. Writes the
    /// subtree's box to lo/hi and returns its reference.
    std::uint32_t build(std::uint32_t* b, std::uint32_t* e, std::size_t depth, float* lo, float* hi) {
        depth_ = std::max(depth_, depth);
        const std::size_t m = static_cast<std::size_t>(e - b);
        if (m <= width) return make_leaf(b, e, lo, hi);
        std::array<std::uint32_t*, width + 1> cut{};
        const std::size_t groups = cluster(b, e, cut);
        const std::size_t id = nodes_.size() / node_bytes_;
        if (id >= leaf_bit) throw error("match::box_tree", "too many nodes");
        nodes_.resize(nodes_.size() + node_bytes_);
        std::vector<float> glo(groups * dim_), ghi(groups * dim_);
        std::uint32_t refs[width];
        std::fill(refs, refs + width, empty);
        for (std::size_t g = 0; g < groups; ++g)
            refs[g] = build(cut[g], cut[g + 1], depth + 1, glo.data() + g * dim_, ghi.data() + g * dim_);
        unsigned char* node = nodes_.data() + id * node_bytes_;   // after the recursion, which grows nodes_
        std::memcpy(node, refs, sizeof refs);
        unsigned char* params = node + sizeof refs;
        std::uint8_t* codes = node + sizeof refs + 8 * dim_;
        for (std::size_t d = 0; d < dim_; ++d) {
            lo[d] = std::numeric_limits<float>::infinity();
            hi[d] = -lo[d];
            for (std::size_t g = 0; g < groups; ++g) {
                lo[d] = std::min(lo[d], glo[g * dim_ + d]);
                hi[d] = std::max(hi[d], ghi[g * dim_ + d]);
            }
            quantize(lo[d], hi[d], glo.data() + d, ghi.data() + d, dim_, groups, params + 8 * d, codes + d * 2 * width);
        }
        return static_cast<std::uint32_t>(id);
    }

    std::uint32_t make_leaf(const std::uint32_t* b, const std::uint32_t* e, float* lo, float* hi) {
        const std::size_t id = leaves_.size() / leaf_bytes_;
        if (id >= leaf_bit) throw error("match::box_tree", "too many leaves");
        leaves_.resize(leaves_.size() + leaf_bytes_);
        unsigned char* leaf = leaves_.data() + id * leaf_bytes_;
        std::uint32_t index[width];
        std::fill(index, index + width, empty);
        // Empty lanes sit at infinity: their distance is never below a finite k-th best.
        std::vector<float> coords(width * dim_, std::numeric_limits<float>::infinity());
        std::fill(lo, lo + dim_, std::numeric_limits<float>::infinity());
        std::fill(hi, hi + dim_, -std::numeric_limits<float>::infinity());
        std::size_t l = 0;
        for (auto* it = b; it != e; ++it, ++l) {
            index[l] = *it;
            const float* p = row(*it);
            for (std::size_t d = 0; d < dim_; ++d) {
                coords[d * width + l] = p[d];
                lo[d] = std::min(lo[d], p[d]);
                hi[d] = std::max(hi[d], p[d]);
            }
        }
        std::memcpy(leaf, index, sizeof index);
        std::memcpy(leaf + sizeof index, coords.data(), coords.size() * sizeof(float));
        return static_cast<std::uint32_t>(id) | leaf_bit;
    }

    static float sq_dist(const float* a, const float* c, std::size_t dim) noexcept {
        float s[8] = {};   // eight partial sums: a float reduction the compiler may vectorise
        std::size_t d = 0;
        for (; d + 8 <= dim; d += 8)
            for (std::size_t l = 0; l < 8; ++l) s[l] += (a[d + l] - c[d + l]) * (a[d + l] - c[d + l]);
        for (; d < dim; ++d) s[0] += (a[d] - c[d]) * (a[d] - c[d]);
        return ((s[0] + s[4]) + (s[2] + s[6])) + ((s[1] + s[5]) + (s[3] + s[7]));
    }

    /// Reorders [b, e) into up to 8 non-empty groups [cut[g], cut[g+1]) and returns their number.
    /// k-means on a sample (k-means++ starts, a few Lloyd rounds), best of a few starts by the sum over
    /// clusters of size x box diagonal (what a query pays for: the query cost followed it far better than
    /// the k-means objective did), then every item to its nearest centre. Near the leaves (<= 64 items),
    /// or when the clusters degenerate, median splits of the widest axis instead: they fill the leaves.
    std::size_t cluster(std::uint32_t* b, std::uint32_t* e, std::array<std::uint32_t*, width + 1>& cut) {
        const std::size_t m = static_cast<std::size_t>(e - b), dim = dim_;
        const std::size_t k = std::min(width, (m + width - 1) / width);
        if (m <= width * width) return median_groups(b, e, k, cut);
        const std::size_t s = std::min(m, std::max(options_.kmeans_sample, k));
        std::vector<std::uint32_t> sample(s);
        for (std::size_t i = 0; i < s; ++i) sample[i] = b[i * m / s];
        std::vector<float> centre(k * dim), best_centre, dmin(s), lo(k * dim), hi(k * dim);
        std::vector<double> sum(k * dim);
        std::vector<std::size_t> count(k);
        std::vector<std::uint8_t> label(m);
        auto nearest = [&](std::uint32_t item) {
            std::size_t best = 0;
            float bd = std::numeric_limits<float>::infinity();
            for (std::size_t c = 0; c < k; ++c) {
                const float dd = sq_dist(row(item), centre.data() + c * dim, dim);
                if (dd < bd) {
                    bd = dd;
                    best = c;
                }
            }
            return static_cast<std::uint8_t>(best);
        };
        double best_cost = std::numeric_limits<double>::infinity();
        for (int attempt = 0; attempt < std::max(1, options_.kmeans_starts); ++attempt) {
            std::fill(dmin.begin(), dmin.end(), std::numeric_limits<float>::infinity());
            std::size_t picked = static_cast<std::size_t>(next_random() % s);
            for (std::size_t c = 0; c < k; ++c) {
                std::copy_n(row(sample[picked]), dim, centre.data() + c * dim);
                double total = 0.0;
                for (std::size_t i = 0; i < s; ++i) {
                    dmin[i] = std::min(dmin[i], sq_dist(row(sample[i]), centre.data() + c * dim, dim));
                    total += dmin[i];
                }
                if (c + 1 == k) break;
                if (!(total > 0.0)) return median_groups(b, e, k, cut);   // the sample is one point
                double pick = static_cast<double>(next_random() >> 11) * 0x1.0p-53 * total;
                picked = s - 1;
                for (std::size_t i = 0; i < s; ++i)
                    if ((pick -= dmin[i]) < 0.0) {
                        picked = i;
                        break;
                    }
            }
            for (int round = 0; round <= options_.kmeans_rounds; ++round) {
                std::fill(sum.begin(), sum.end(), 0.0);
                std::fill(count.begin(), count.end(), 0);
                std::fill(lo.begin(), lo.end(), std::numeric_limits<float>::infinity());
                std::fill(hi.begin(), hi.end(), -std::numeric_limits<float>::infinity());
                for (std::size_t i = 0; i < s; ++i) {
                    const std::size_t c = nearest(sample[i]);
                    ++count[c];
                    const float* p = row(sample[i]);
                    for (std::size_t d = 0; d < dim; ++d) {
                        sum[c * dim + d] += p[d];
                        lo[c * dim + d] = std::min(lo[c * dim + d], p[d]);
                        hi[c * dim + d] = std::max(hi[c * dim + d], p[d]);
                    }
                }
                if (round == options_.kmeans_rounds) break;   // the last pass only measures
                for (std::size_t c = 0; c < k; ++c)
                    if (count[c])
                        for (std::size_t d = 0; d < dim; ++d)
                            centre[c * dim + d] = static_cast<float>(sum[c * dim + d] / static_cast<double>(count[c]));
            }
            double cost = 0.0;
            for (std::size_t c = 0; c < k; ++c) {
                if (!count[c]) continue;
                double diagonal2 = 0.0;
                for (std::size_t d = 0; d < dim; ++d) {
                    const double extent = static_cast<double>(hi[c * dim + d]) - lo[c * dim + d];
                    diagonal2 += extent * extent;
                }
                cost += static_cast<double>(count[c]) * std::sqrt(diagonal2);
            }
            if (cost < best_cost) {
                best_cost = cost;
                best_centre = centre;
            }
        }
        centre = best_centre;
        std::fill(count.begin(), count.end(), 0);
        for (std::size_t i = 0; i < m; ++i) ++count[label[i] = nearest(b[i])];
        // One cluster with nearly everything would make a deep, useless chain: split instead.
        const std::size_t largest = *std::max_element(count.begin(), count.end());
        if (largest == m || largest > m - m / 16) return median_groups(b, e, k, cut);
        std::vector<std::uint32_t> tmp(b, e);
        std::size_t at = 0, groups = 0;
        for (std::size_t c = 0; c < k; ++c) {
            if (!count[c]) continue;
            cut[groups++] = b + at;
            for (std::size_t i = 0; i < m; ++i)
                if (label[i] == c) b[at++] = tmp[i];
        }
        cut[groups] = e;
        return groups;
    }

    /// k groups of nearly equal size by recursive median splits of the widest axis (ties by index, so
    /// even equal points split evenly).
    std::size_t median_groups(std::uint32_t* b, std::uint32_t* e, std::size_t k,
                              std::array<std::uint32_t*, width + 1>& cut) const {
        cut[0] = b;
        cut[k] = e;
        split_into(b, e, 0, k, cut);
        return k;
    }
    void split_into(std::uint32_t* b, std::uint32_t* e, std::size_t g0, std::size_t g1,
                    std::array<std::uint32_t*, width + 1>& cut) const {
        if (g1 - g0 < 2) return;
        const std::size_t dim = dim_;
        std::size_t axis = 0;
        float widest = -1.0f;
        for (std::size_t d = 0; d < dim; ++d) {
            float lo = std::numeric_limits<float>::infinity(), hi = -lo;
            for (auto* it = b; it != e; ++it) {
                lo = std::min(lo, row(*it)[d]);
                hi = std::max(hi, row(*it)[d]);
            }
            if (hi - lo > widest) {
                widest = hi - lo;
                axis = d;
            }
        }
        const std::size_t gm = (g0 + g1) / 2;
        auto* mid = b + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(e - b) * (gm - g0) / (g1 - g0));
        std::nth_element(b, mid, e, [&](std::uint32_t x, std::uint32_t y) {
            const float cx = row(x)[axis], cy = row(y)[axis];
            return cx < cy || (cx == cy && x < y);
        });
        cut[gm] = mid;
        split_into(b, mid, g0, gm, cut);
        split_into(mid, e, gm, g1, cut);
    }

    /// Byte codes for the children's [lo, hi] (child g at clo[g * stride]) within the node's [L, H] on
    /// one dimension, rounded outwards: at query time base + code * scale (in float, fused or not) is
    /// <= every child's lo and >= its hi, so the bound stays a lower bound. `margin` covers the float
    /// evaluation (a few ulps).
    static void quantize(float L, float H, const float* clo, const float* chi, std::size_t stride,
                         std::size_t groups, unsigned char* params, std::uint8_t* codes) {
        const double margin = 0x1.0p-21 * (std::fabs(static_cast<double>(L)) + std::fabs(static_cast<double>(H)));
        float scale = static_cast<float>((static_cast<double>(H) - L + 2.0 * margin) / 255.0);
        while (static_cast<double>(L) + 255.0 * static_cast<double>(scale) - margin < H)
            scale = std::nextafter(scale, std::numeric_limits<float>::infinity());
        std::memcpy(params, &L, sizeof L);
        std::memcpy(params + sizeof L, &scale, sizeof scale);
        auto value = [&](int c) { return static_cast<double>(L) + c * static_cast<double>(scale); };
        for (std::size_t g = 0; g < width; ++g) {
            if (g >= groups) {   // no child: an inverted box (the search skips it anyway)
                codes[g] = 255;
                codes[width + g] = 0;
                continue;
            }
            const double l = clo[g * stride], h = chi[g * stride];
            int cl = 0, ch = 0;   // a zero scale (all equal to L = 0): code 0 is exact
            if (scale > 0.0f) {
                cl = static_cast<int>(std::clamp(std::floor((l - L) / scale), 0.0, 255.0));
                while (cl > 0 && value(cl) + margin > l) --cl;   // code 0 is L itself: exact
                ch = static_cast<int>(std::clamp(std::ceil((h - L) / scale), 0.0, 255.0));
                while (ch < 255 && value(ch) - margin < h) ++ch;
            }
            codes[g] = static_cast<std::uint8_t>(cl);
            codes[width + g] = static_cast<std::uint8_t>(ch);
        }
    }

    // --- Query -------------------------------------------------------------------------------------

    template <class Excluded>
    void search(const float* q, knn_result& result, Excluded& excluded, std::uint64_t* heap,
                           query_stats* stats) const {
        // Keys: the bound's bits above the reference. Bounds are >= 0, and non-negative floats order
        // like their bit patterns, so the smallest key is the nearest box.
        auto key = [](float bound, std::uint32_t ref) {
            std::uint32_t bits;
            std::memcpy(&bits, &bound, sizeof bits);
            return (std::uint64_t{bits} << 32) | ref;
        };
        std::size_t size = 0;
        auto greater = [](std::uint64_t a, std::uint64_t b) { return a > b; };
        heap[size++] = key(0.0f, root_);
        while (size) {
            std::pop_heap(heap, heap + size, greater);
            const std::uint64_t top = heap[--size];
            const auto ref = static_cast<std::uint32_t>(top);
            const auto bits = static_cast<std::uint32_t>(top >> 32);
            float bound;
            std::memcpy(&bound, &bits, sizeof bound);
            if (bound > limit(result.worst())) break;   // every box left is farther
            if (ref & leaf_bit) {
                if (stats) ++stats->leaves;
                scan_leaf(ref & ~leaf_bit, q, result, excluded);
                continue;
            }
            if (stats) ++stats->nodes;
            const unsigned char* node = nodes_.data() + std::size_t{ref} * node_bytes_;
            alignas(32) float b[width];
            const float lim = limit(result.worst());
            if (!child_bounds(node, q, lim, b)) continue;
            std::uint32_t refs[width];
            std::memcpy(refs, node, sizeof refs);
            for (std::size_t g = 0; g < width; ++g) {
                if (refs[g] == empty || b[g] > lim) continue;
                const std::uint32_t c = refs[g];
                detail::prefetch(c & leaf_bit ? leaves_.data() + std::size_t{c & ~leaf_bit} * leaf_bytes_
                                              : nodes_.data() + std::size_t{c} * node_bytes_,
                                 prefetch_bytes);
                heap[size++] = key(b[g], c);
                std::push_heap(heap, heap + size, greater);
            }
        }
    }

    static constexpr std::size_t prefetch_bytes = 128;

    /// Lower bounds of the squared distance from q to the 8 child boxes of `node` (dimension by
    /// dimension, four accumulators so additions do not wait on each other); false when all of them
    /// exceed `lim` (checked every 8 dimensions).
    bool child_bounds(const unsigned char* node, const float* q, float lim, float* out) const noexcept {
        const std::size_t dim = this->dim();
        const unsigned char* params = node + 4 * width;
        const std::uint8_t* codes = params + 8 * dim;
        detail::f8 acc[4], lo, hi, x, sum;
        for (auto& a : acc) detail::zero(a);
        detail::zero(sum);
        auto step = [&](detail::f8& a, std::size_t d) {
            float base, scale;
            std::memcpy(&base, params + 8 * d, sizeof base);
            std::memcpy(&scale, params + 8 * d + 4, sizeof scale);
            detail::dequantize(lo, codes + d * 2 * width, base, scale);
            detail::dequantize(hi, codes + d * 2 * width + width, base, scale);
            detail::broadcast(x, q[d]);
            detail::add_sq_gap(a, lo, hi, x);
        };
        for (std::size_t d = 0; d < dim;) {
            const std::size_t stop = std::min(d + 8, dim);
            for (; d + 4 <= stop; d += 4) {
                step(acc[0], d);
                step(acc[1], d + 1);
                step(acc[2], d + 2);
                step(acc[3], d + 3);
            }
            for (; d < stop; ++d) step(acc[0], d);
            detail::combine(sum, acc);
            if (!detail::any_le(sum, lim)) return false;
        }
        std::memcpy(out, &sum, sizeof(float) * width);
        return true;
    }

    /// Distances from q to the points of leaf `id` (summed exactly like child_bounds), abandoned once all
    /// 8 exceed the k-th best; the others are offered.
    template <class Excluded>
    void scan_leaf(std::uint32_t id, const float* q, knn_result& result, Excluded& excluded) const {
        const std::size_t dim = this->dim();
        const unsigned char* leaf = leaves_.data() + std::size_t{id} * leaf_bytes_;
        const unsigned char* coords = leaf + 4 * width;
        const float lim = result.worst();
        detail::f8 acc[4], p, x, sum;
        for (auto& a : acc) detail::zero(a);
        detail::zero(sum);
        auto step = [&](detail::f8& a, std::size_t d) {
            detail::load(p, coords + d * 4 * width);
            detail::broadcast(x, q[d]);
            detail::add_sq_diff(a, p, x);
        };
        for (std::size_t d = 0; d < dim;) {
            const std::size_t stop = std::min(d + 8, dim);
            for (; d + 4 <= stop; d += 4) {
                step(acc[0], d);
                step(acc[1], d + 1);
                step(acc[2], d + 2);
                step(acc[3], d + 3);
            }
            for (; d < stop; ++d) step(acc[0], d);
            detail::combine(sum, acc);
            if (!detail::any_le(sum, lim)) return;
        }
        std::uint32_t indices[width];
        std::memcpy(indices, leaf, sizeof indices);
        for (std::size_t l = 0; l < width; ++l) {
            const std::uint32_t index = indices[l];
            const float d2 = detail::lane(sum, static_cast<int>(l));
            if (index != empty && d2 <= result.worst() && !excluded(index)) result.offer(index, d2);
        }
    }

    box_tree_options options_;
    std::size_t n_ = 0, dim_ = 0, node_bytes_ = 0, leaf_bytes_ = 0, depth_ = 0;
    std::uint32_t root_ = 0;
    detail::principal_frame frame_;
    // Bytes, read and written with memcpy (no aliasing questions; the loads compile to plain moves).
    // Node: 8 child refs, then per dimension (base, scale) floats, then per dimension 8 lo and 8 hi codes.
    std::vector<unsigned char> nodes_;
    // Leaf: 8 point indices (`empty` for unused lanes), then per dimension the 8 lanes' coordinates.
    std::vector<unsigned char> leaves_;
    std::vector<float> y_;   // build only: the transformed points, row-major
    std::uint64_t detail_rng_ = 0;
};

}  // namespace s2m::match
