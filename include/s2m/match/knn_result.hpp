// The answer of a k-nearest-neighbour query, and the memory a query works in.
//
// A query fills a caller-owned knn_result: at most k (index, squared distance) pairs sorted by distance,
// ties broken by the lower index. The result also carries the scratch memory the indices need (a
// transformed query, a traversal stack), so that once it has grown to size (first use, or the index's
// prepare()) a query allocates nothing. One result per thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace s2m::match {

struct neighbor {
    std::uint32_t index;   // position of the point in the set the index was built from
    float distance2;       // weighted squared distance
    friend bool operator==(const neighbor&, const neighbor&) = default;
};

/// The exclusion predicate that excludes nothing (compiled away).
struct no_exclusion {
    constexpr bool operator()(std::uint32_t) const noexcept { return false; }
};

class knn_result {
public:
    knn_result() = default;
    explicit knn_result(std::size_t k) { items_.reserve(k); }

    std::size_t size() const noexcept { return n_; }
    bool empty() const noexcept { return n_ == 0; }
    const neighbor& operator[](std::size_t i) const noexcept { return items_[i]; }
    const neighbor* begin() const noexcept { return items_.data(); }
    const neighbor* end() const noexcept { return items_.data() + n_; }
    std::span<const neighbor> neighbors() const noexcept { return {items_.data(), n_}; }
    /// The k the last query asked for (size() is less when fewer points were eligible).
    std::size_t k() const noexcept { return k_; }

    // --- For index implementations ------------------------------------------------------------
    /// Empties the result for a query of k; allocates only when k exceeds what it has held before.
    void start(std::size_t k) {
        if (items_.size() < k) items_.resize(k);
        k_ = k;
        n_ = 0;
        worst_ = k == 0 ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
    }
    /// The distance a point must not exceed to enter: the k-th best so far, +inf while fewer than k
    /// (a point at exactly this distance enters only with a lower index than the current k-th).
    float worst() const noexcept { return worst_; }
    /// Offers a candidate; keeps the k best by (distance, index).
    void offer(std::uint32_t index, float d2) noexcept {
        if (d2 > worst_) return;
        std::size_t i = n_;
        if (n_ == k_) {
            const neighbor& last = items_[k_ - 1];
            if (d2 == last.distance2 && index > last.index) return;
            i = k_ - 1;
        } else {
            ++n_;
        }
        // Insertion: k is small, and most offers that pass the test above land near the end.
        while (i > 0 && (items_[i - 1].distance2 > d2 ||
                         (items_[i - 1].distance2 == d2 && items_[i - 1].index > index))) {
            items_[i] = items_[i - 1];
            --i;
        }
        items_[i] = {index, d2};
        if (n_ == k_) worst_ = items_[k_ - 1].distance2;
    }

    /// Scratch for the indices: contents unspecified between queries; grows, never shrinks.
    std::span<float> scratch_floats(std::size_t n) {
        if (floats_.size() < n) floats_.resize(n);
        return {floats_.data(), n};
    }
    std::span<double> scratch_doubles(std::size_t n) {
        if (doubles_.size() < n) doubles_.resize(n);
        return {doubles_.data(), n};
    }
    std::span<std::uint64_t> scratch_keys(std::size_t n) {
        if (keys_.size() < n) keys_.resize(n);
        return {keys_.data(), n};
    }
    std::span<std::uint32_t> scratch_indices(std::size_t n) {
        if (indices_.size() < n) indices_.resize(n);
        return {indices_.data(), n};
    }

private:
    std::vector<neighbor> items_;
    std::size_t k_ = 0, n_ = 0;
    float worst_ = std::numeric_limits<float>::infinity();
    std::vector<float> floats_;
    std::vector<double> doubles_;
    std::vector<std::uint32_t> indices_;
    std::vector<std::uint64_t> keys_;
};

}  // namespace s2m::match
