// The brute-force scan (the reference of the other tests) against a plain double-precision scan, and
// the result's ordering rules.
#include <s2m/match/brute_force.hpp>

#include "match_check.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <numeric>

using namespace s2m;

namespace {

/// The k nearest by sorting every exact distance: the definition itself.
std::vector<std::uint32_t> definition(const bench::point_set& s, std::span<const float> w, std::span<const float> q,
                                      std::size_t k, const std::vector<bool>& excluded = {}) {
    std::vector<std::pair<double, std::uint32_t>> all;
    for (std::uint32_t i = 0; i < s.size(); ++i)
        if (excluded.empty() || !excluded[i])
            all.push_back({test::exact_distance2({s.row(i), s.dim}, q, w), i});
    std::sort(all.begin(), all.end());
    std::vector<std::uint32_t> out;
    for (std::size_t r = 0; r < std::min(k, all.size()); ++r) out.push_back(all[r].second);
    return out;
}

}  // namespace

TEST_CASE("knn_result keeps the k best by distance, ties to the lower index") {
    match::knn_result r;
    r.start(3);
    CHECK(r.worst() == std::numeric_limits<float>::infinity());
    r.offer(7, 2.0f);
    r.offer(5, 1.0f);
    r.offer(9, 2.0f);
    CHECK(r.size() == 3);
    CHECK(r.worst() == 2.0f);
    r.offer(3, 2.0f);   // ties with the worst, lower index: enters, 9 leaves
    r.offer(8, 2.0f);   // ties, higher index: stays out
    r.offer(1, 5.0f);
    REQUIRE(r.size() == 3);
    CHECK(r[0] == match::neighbor{5, 1.0f});
    CHECK(r[1] == match::neighbor{3, 2.0f});
    CHECK(r[2] == match::neighbor{7, 2.0f});
    r.start(0);
    r.offer(1, 0.0f);
    CHECK(r.empty());
}

TEST_CASE("brute force equals the definition: dimensions around the SIMD width, weights, k") {
    for (std::size_t dim : {1u, 3u, 7u, 8u, 9u, 16u, 23u, 45u, 57u}) {
        const auto s = bench::uniform_points(700, dim, 11 + dim);
        const auto queries = bench::uniform_points(20, dim, 99 + dim);
        std::vector<float> w(dim);
        bench::rng r(dim);
        for (auto& v : w) v = static_cast<float>(r.uniform(0.0, 2.0));
        w[0] = 0.0f;   // a dimension that does not count
        match::brute_force<> bf(match::dense_points<>(s.points, dim), w);
        match::knn_result got;
        for (std::size_t k : {1u, 5u, 20u}) {
            for (std::size_t qi = 0; qi < queries.size(); ++qi) {
                std::span<const float> q(queries.row(qi), dim);
                bf.knn(q, k, got);
                const auto want = definition(s, w, q, k);
                REQUIRE(got.size() == want.size());
                for (std::size_t i = 0; i < want.size(); ++i) {
                    INFO("dim " << dim << " k " << k << " rank " << i);
                    if (got[i].index != want[i]) {   // only a float near-tie may differ
                        const double a = test::exact_distance2({s.row(got[i].index), dim}, q, w);
                        const double b = test::exact_distance2({s.row(want[i]), dim}, q, w);
                        CHECK(std::fabs(a - b) <= 1e-5 * b);
                    }
                }
            }
        }
    }
}

TEST_CASE("brute force: fixed dimension gives the same answers as dynamic") {
    const auto s = bench::uniform_points(500, 45, 3);
    const auto queries = bench::uniform_points(10, 45, 4);
    match::brute_force<> dyn(match::dense_points<>(s.points, 45));
    match::brute_force<45> fixed(match::dense_points<45>(s.points));
    match::knn_result a, b;
    for (std::size_t qi = 0; qi < queries.size(); ++qi) {
        dyn.knn({queries.row(qi), 45}, 7, a);
        fixed.knn({queries.row(qi), 45}, 7, b);
        CHECK(std::equal(a.begin(), a.end(), b.begin(), b.end()));
    }
}

TEST_CASE("brute force: exclusion, ties, degenerate sets") {
    const auto base = bench::uniform_points(50, 5, 8);
    const auto s = test::with_duplicates(base, 3, 1);   // every point three times
    match::brute_force<> bf(match::dense_points<>(s.points, 5));
    match::knn_result got;
    std::span<const float> q(base.row(0), 5);
    bf.knn(q, 3, got);
    REQUIRE(got.size() == 3);
    CHECK(got[0].distance2 == 0.0f);
    CHECK(got[2].distance2 == 0.0f);
    CHECK(got[0].index < got[1].index);
    CHECK(got[1].index < got[2].index);

    // Excluded points never come back, even when that leaves fewer than k.
    bf.knn(q, 10, got, [](std::uint32_t i) { return i % 2 == 0; });
    for (auto nb : got) CHECK(nb.index % 2 == 1);
    bf.knn(q, 10, got, [](std::uint32_t) { return true; });
    CHECK(got.empty());
    bf.knn(q, 10, got, [](std::uint32_t i) { return i > 2; });
    CHECK(got.size() == 3);

    // k > N, k = 0, N = 1, N = 0.
    bf.knn(q, 1000, got);
    CHECK(got.size() == s.size());
    bf.knn(q, 0, got);
    CHECK(got.empty());
    std::vector<float> one = {1, 2, 3, 4, 5};
    match::brute_force<> single(match::dense_points<>(one, 5));
    single.knn(one, 4, got);
    REQUIRE(got.size() == 1);
    CHECK(got[0] == match::neighbor{0, 0.0f});
    std::vector<float> none;
    match::brute_force<> empty(match::dense_points<>(none, 5));
    empty.knn(one, 4, got);
    CHECK(got.empty());

    // All points equal: the k lowest indices.
    std::vector<float> same(40 * 5, 0.25f);
    match::brute_force<> equal(match::dense_points<>(same, 5));
    equal.knn(one, 6, got);
    REQUIRE(got.size() == 6);
    for (std::uint32_t i = 0; i < 6; ++i) CHECK(got[i].index == i);
}

TEST_CASE("brute force: bad input is an s2m::error") {
    std::vector<float> pts(30, 0.0f);
    CHECK_THROWS_AS(match::dense_points<>(pts, 7), error);            // not whole points
    CHECK_THROWS_AS(match::dense_points<>(pts, 0), error);
    CHECK_THROWS_AS(match::dense_points<4>(std::span<const float>(pts), 5), error);   // wrong fixed dimension
    const std::vector<float> two = {1.0f, 1.0f};
    CHECK_THROWS_AS(match::brute_force<>(match::dense_points<>(pts, 3), two), error);   // weight count
    const std::vector<float> negative = {1.0f, -1.0f, 1.0f};
    CHECK_THROWS_AS(match::brute_force<>(match::dense_points<>(pts, 3), negative), error);
    const std::vector<float> nan = {1.0f, std::nanf(""), 1.0f};
    CHECK_THROWS_AS(match::brute_force<>(match::dense_points<>(pts, 3), nan), error);
    match::brute_force<> bf(match::dense_points<>(pts, 3));
    match::knn_result r;
    CHECK_THROWS_AS(bf.knn(two, 1, r), error);   // query of the wrong size
}
