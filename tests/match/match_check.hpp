// Helpers for the matcher tests: the brute-force comparison rule of the issue, and point sets.
//
// "Results equal brute force: same indices wherever the distances differ by more than 1e-5 relative;
// ties go to the lower index." Distances are judged exactly (in double, from the input points), so the
// rule does not depend on either side's float rounding.
#pragma once

#include <s2m/match/brute_force.hpp>
#include <s2m/match/knn_result.hpp>

#include "../../bench/match_data.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <span>
#include <string>
#include <vector>

namespace s2m::test {

inline double exact_distance2(std::span<const float> a, std::span<const float> b, std::span<const float> w) {
    double s = 0.0;
    for (std::size_t d = 0; d < a.size(); ++d) {
        const double x = static_cast<double>(a[d]) - static_cast<double>(b[d]);
        s += (w.empty() ? 1.0 : static_cast<double>(w[d])) * x * x;
    }
    return s;
}

/// A scale for absolute tolerances: float rounding of coordinates of this size.
inline double magnitude2(std::span<const float> a, std::span<const float> b, std::span<const float> w) {
    double s = 0.0;
    for (std::size_t d = 0; d < a.size(); ++d) {
        const double x = std::fabs(static_cast<double>(a[d])) + std::fabs(static_cast<double>(b[d]));
        s += (w.empty() ? 1.0 : static_cast<double>(w[d])) * x * x;
    }
    return s;
}

struct check_context {
    const bench::point_set* points;
    std::span<const float> weights;
    std::span<const float> query;
};

/// Checks `got` against the brute-force `ref` for one query, by the rule. `excluded(i)` must be
/// the predicate both used.
template <class Excluded>
void check_same(const match::knn_result& got, const match::knn_result& ref, const check_context& c,
                Excluded&& excluded, const std::string& what) {
    INFO(what);
    const std::size_t dim = c.points->dim;
    auto row = [&](std::uint32_t i) { return std::span<const float>(c.points->row(i), dim); };
    REQUIRE(got.size() == ref.size());
    std::set<std::uint32_t> seen;
    for (std::size_t r = 0; r < got.size(); ++r) {
        const auto g = got[r], e = ref[r];
        INFO("rank " << r << ": got " << g.index << " (" << g.distance2 << "), brute force " << e.index << " ("
                     << e.distance2 << ")");
        REQUIRE(g.index < c.points->size());
        CHECK_FALSE(excluded(g.index));
        CHECK(seen.insert(g.index).second);
        if (r > 0) {   // sorted by (distance, index)
            const auto p = got[r - 1];
            CHECK((p.distance2 < g.distance2 || (p.distance2 == g.distance2 && p.index < g.index)));
        }
        const double dg = exact_distance2(row(g.index), c.query, c.weights);
        const double de = exact_distance2(row(e.index), c.query, c.weights);
        const double slack = 1e-9 * magnitude2(row(g.index), c.query, c.weights);
        // The reported distance is the distance, to float rounding.
        CHECK(std::fabs(static_cast<double>(g.distance2) - dg) <= 1e-5 * dg + slack);
        if (g.index != e.index) {
            // Only a tie may swap indices, and an exact tie between equal points goes to the lower index.
            CHECK(std::fabs(dg - de) <= 1e-5 * std::max(dg, de) + slack);
            const bool same_point = std::equal(row(g.index).begin(), row(g.index).end(), row(e.index).begin());
            CHECK_FALSE(same_point);
        }
    }
}

/// Brute force and `index` on the same query and predicate, compared.
template <class Index, class Excluded = match::no_exclusion>
void compare_query(const Index& index, const match::brute_force<>& bf, const bench::point_set& points,
                   std::span<const float> weights, std::span<const float> query, std::size_t k,
                   match::knn_result& got, match::knn_result& ref, Excluded excluded = {},
                   const std::string& what = "") {
    index.knn(query, k, got, excluded);
    bf.knn(query, k, ref, excluded);
    check_same(got, ref, {&points, weights, query}, excluded, what + " k=" + std::to_string(k));
}

/// Points with every point of `base` repeated `copies` times at shuffled positions (ties everywhere).
inline bench::point_set with_duplicates(const bench::point_set& base, std::size_t copies, std::uint64_t seed) {
    bench::point_set out;
    out.dim = base.dim;
    const std::size_t n = base.size() * copies;
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i % base.size();
    bench::rng r(seed);
    for (std::size_t i = n; i > 1; --i) std::swap(order[i - 1], order[r.below(i)]);
    out.points.resize(n * base.dim);
    for (std::size_t i = 0; i < n; ++i)
        std::copy_n(base.row(order[i]), base.dim, out.points.data() + i * base.dim);
    return out;
}

}  // namespace s2m::test
