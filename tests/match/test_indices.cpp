// The indices (kdtree, box_tree) against brute force, by the rule: uniform and motion-like
// sets, k = 1, 5, 20, duplicated points, exclusion predicates, fixed and dynamic dimensions, and the
// degenerate sets. No timing here: that is bench/bench_match.cpp.
#include <s2m/match/box_tree.hpp>
#include <s2m/match/brute_force.hpp>
#include <s2m/match/kdtree.hpp>

#include "match_check.hpp"

#include <doctest/doctest.h>

#include <limits>

using namespace s2m;

namespace {

constexpr std::size_t ks[] = {1, 5, 20};

std::vector<float> random_weights(std::size_t dim, std::uint64_t seed) {
    bench::rng r(seed);
    std::vector<float> w(dim);
    for (auto& v : w) v = static_cast<float>(r.uniform(0.1, 2.0));
    return w;
}

/// Every query of `queries` at every k, with and without a predicate.
template <class Index, class Excluded = match::no_exclusion>
void compare_all(const bench::point_set& s, std::span<const float> w, const bench::point_set& queries,
                 const char* what, Excluded excluded = {}) {
    const Index index(match::dense_points<>(s.points, s.dim), w);
    const match::brute_force<> bf(match::dense_points<>(s.points, s.dim), w);
    match::knn_result got, ref;
    index.prepare(got, 20);
    for (std::size_t qi = 0; qi < queries.size(); ++qi)
        for (std::size_t k : ks)
            test::compare_query(index, bf, s, w, {queries.row(qi), s.dim}, k, got, ref, excluded,
                                std::string(what) + " query " + std::to_string(qi));
}

/// Queries that are points of the set itself (distance 0 to themselves, and close to their neighbours).
bench::point_set rows_of(const bench::point_set& s, std::size_t count, std::uint64_t seed) {
    bench::rng r(seed);
    bench::point_set q;
    q.dim = s.dim;
    for (std::size_t i = 0; i < count; ++i) {
        const float* p = s.row(r.below(s.size()));
        q.points.insert(q.points.end(), p, p + s.dim);
    }
    return q;
}

}  // namespace

TEST_CASE_TEMPLATE("index equals brute force on uniform random points", Index, match::kdtree<>, match::box_tree<>) {
    for (std::size_t dim : {1u, 2u, 3u, 8u, 13u, 45u}) {
        const auto s = bench::uniform_points(3000, dim, 100 + dim);
        const auto w = random_weights(dim, dim);
        compare_all<Index>(s, w, bench::uniform_points(15, dim, 200 + dim), "uniform queries");
        compare_all<Index>(s, {}, rows_of(s, 10, dim), "set points, unit weights");
    }
}

TEST_CASE_TEMPLATE("index equals brute force on smooth motion-like trajectories", Index, match::kdtree<>,
                   match::box_tree<>) {
    for (std::size_t dim : {45u, 57u}) {
        const auto m = bench::synthetic_motion(20000, 25, dim, 7 + dim);
        compare_all<Index>(m.set, m.weights, m.queries, "controller queries");
        // The matcher's use: a frame of the set as the query, its own neighbourhood and clip ends excluded.
        const auto& clips = m.set.clip_begin;
        auto clip_of = [&](std::uint32_t i) {
            return static_cast<std::size_t>(std::upper_bound(clips.begin(), clips.end(), i) - clips.begin() - 1);
        };
        const Index index(match::dense_points<>(m.set.points, dim), m.weights);
        const match::brute_force<> bf(match::dense_points<>(m.set.points, dim), m.weights);
        match::knn_result got, ref;
        bench::rng r(dim);
        for (int qi = 0; qi < 20; ++qi) {
            const auto frame = static_cast<std::uint32_t>(r.below(m.set.size()));
            auto excluded = [&](std::uint32_t i) {
                const std::size_t c = clip_of(i);
                const bool near_end = i + 30 >= clips[c + 1];
                const bool near_frame = i + 10 >= frame && i <= frame + 10;
                return near_end || near_frame;
            };
            for (std::size_t k : ks)
                test::compare_query(index, bf, m.set, m.weights, {m.set.row(frame), dim}, k, got, ref, excluded,
                                    "frame " + std::to_string(frame));
        }
    }
}

TEST_CASE_TEMPLATE("index: duplicated points tie to the lower index", Index, match::kdtree<>, match::box_tree<>) {
    {
        const auto s = test::with_duplicates(bench::uniform_points(400, 45, 5), 3, 2);
        compare_all<Index>(s, random_weights(45, 3), rows_of(s, 15, 4), "uniform duplicates");
    }
    {
        const auto m = bench::synthetic_motion(3000, 10, 45, 5);
        const auto s = test::with_duplicates(m.set, 3, 6);
        compare_all<Index>(s, m.weights, rows_of(s, 10, 7), "motion duplicates");
        compare_all<Index>(s, m.weights, m.queries, "motion duplicates, controller queries");
        // Exactly k copies at distance 0: the result is those copies, in index order.
        const Index index(match::dense_points<>(s.points, 45), m.weights);
        match::knn_result got;
        index.knn({s.row(0), 45}, 3, got);
        REQUIRE(got.size() == 3);
        for (const auto& nb : got) CHECK(nb.distance2 == 0.0f);
        CHECK(got[0].index < got[1].index);
        CHECK(got[1].index < got[2].index);
    }
}

TEST_CASE_TEMPLATE("index: exclusion predicates", Index, match::kdtree<>, match::box_tree<>) {
    const auto m = bench::synthetic_motion(8000, 10, 45, 9);
    compare_all<Index>(m.set, m.weights, m.queries, "odd indices only", [](std::uint32_t i) { return i % 2 == 0; });
    compare_all<Index>(m.set, m.weights, m.queries, "a window", [](std::uint32_t i) { return i >= 1000 && i < 7000; });
    const Index index(match::dense_points<>(m.set.points, 45), m.weights);
    match::knn_result got;
    std::span<const float> q(m.queries.row(0), 45);
    index.knn(q, 5, got, [](std::uint32_t) { return true; });
    CHECK(got.empty());
    index.knn(q, 5, got, [](std::uint32_t i) { return i != 4321 && i != 17; });
    REQUIRE(got.size() == 2);
    CHECK((got[0].index == 17 || got[0].index == 4321));
}

TEST_CASE_TEMPLATE("index: degenerate sets", Index, match::kdtree<>, match::box_tree<>) {
    match::knn_result got;
    const std::vector<float> q = {0.5f, -1.0f, 2.0f};
    SUBCASE("empty") {
        const std::vector<float> none;
        const Index index(match::dense_points<>(none, 3));
        CHECK(index.size() == 0);
        index.knn(q, 3, got);
        CHECK(got.empty());
    }
    SUBCASE("one point, k larger than the set") {
        const std::vector<float> one = {1.0f, 2.0f, 3.0f};
        const Index index(match::dense_points<>(one, 3));
        index.knn(q, 5, got);
        REQUIRE(got.size() == 1);
        CHECK(got[0].index == 0);
        CHECK(got[0].distance2 == doctest::Approx(0.25 + 9.0 + 1.0));
        index.knn(q, 0, got);
        CHECK(got.empty());
    }
    SUBCASE("all points equal") {
        const std::vector<float> same(1000 * 3, 1.5f);
        const Index index(match::dense_points<>(same, 3));
        index.knn(q, 20, got);
        REQUIRE(got.size() == 20);
        for (std::uint32_t i = 0; i < 20; ++i) CHECK(got[i].index == i);
        index.knn(q, 5, got, [](std::uint32_t i) { return i < 500; });
        REQUIRE(got.size() == 5);
        for (std::uint32_t i = 0; i < 5; ++i) CHECK(got[i].index == 500 + i);
    }
    SUBCASE("k larger than the set, as many as there are") {
        const auto s = bench::uniform_points(37, 3, 1);
        const Index index(match::dense_points<>(s.points, 3));
        const match::brute_force<> bf(match::dense_points<>(s.points, 3));
        match::knn_result ref;
        test::compare_query(index, bf, s, {}, q, 100, got, ref);
        CHECK(got.size() == 37);
    }
    SUBCASE("points on a line (one dimension varies)") {
        bench::point_set s;
        s.dim = 3;
        for (int i = 0; i < 500; ++i) s.points.insert(s.points.end(), {0.0f, static_cast<float>(i % 50), 0.0f});
        const Index index(match::dense_points<>(s.points, 3));
        const match::brute_force<> bf(match::dense_points<>(s.points, 3));
        match::knn_result ref;
        for (std::size_t k : ks) test::compare_query(index, bf, s, {}, q, k, got, ref);
    }
}

TEST_CASE("fixed dimensions give the same answers as dynamic ones") {
    const auto m = bench::synthetic_motion(6000, 10, 45, 21);
    const match::dense_points<> pts(m.set.points, 45);
    const match::kdtree<> kd(pts, m.weights);
    const match::kdtree<45> kd45(pts, m.weights);
    const match::box_tree<> bt(pts, m.weights);
    const match::box_tree<45> bt45(pts, m.weights);
    match::knn_result a, b, c, d;
    for (std::size_t qi = 0; qi < m.queries.size(); ++qi) {
        std::span<const float> q(m.queries.row(qi), 45);
        kd.knn(q, 5, a);
        kd45.knn(q, 5, b);
        bt.knn(q, 5, c);
        bt45.knn(q, 5, d);
        CHECK(std::equal(a.begin(), a.end(), b.begin(), b.end()));
        CHECK(std::equal(c.begin(), c.end(), d.begin(), d.end()));
    }
    const auto s3 = bench::uniform_points(2000, 3, 4);
    const match::kdtree<3> kd3(match::dense_points<3>(s3.points));
    const match::box_tree<3> bt3(match::dense_points<3>(s3.points));
    const match::brute_force<3> bf3(match::dense_points<3>(s3.points));
    const auto queries = bench::uniform_points(20, 3, 5);
    for (std::size_t qi = 0; qi < queries.size(); ++qi) {
        std::span<const float> q(queries.row(qi), 3);
        bf3.knn(q, 5, c);
        kd3.knn(q, 5, a);
        bt3.knn(q, 5, b);
        test::check_same(a, c, {&s3, {}, q}, match::no_exclusion{}, "kdtree<3>");
        test::check_same(b, c, {&s3, {}, q}, match::no_exclusion{}, "box_tree<3>");
    }
}

TEST_CASE("box_tree with principal axes is exact too") {
    const auto m = bench::synthetic_motion(8000, 15, 45, 31);
    match::box_tree_options o;
    o.principal_axes = true;
    const match::box_tree<> index(match::dense_points<>(m.set.points, 45), m.weights, o);
    const match::brute_force<> bf(match::dense_points<>(m.set.points, 45), m.weights);
    match::knn_result got, ref;
    for (std::size_t qi = 0; qi < m.queries.size(); ++qi)
        for (std::size_t k : ks)
            test::compare_query(index, bf, m.set, m.weights, {m.queries.row(qi), 45}, k, got, ref);
}

TEST_CASE("a prepared result does not grow during queries") {
    const auto m = bench::synthetic_motion(5000, 10, 45, 41);
    const match::box_tree<> bt(match::dense_points<>(m.set.points, 45), m.weights);
    const match::kdtree<> kd(match::dense_points<>(m.set.points, 45), m.weights);
    match::knn_result r;
    bt.prepare(r, 20);
    kd.prepare(r, 20);
    const auto* before = r.neighbors().data();
    for (std::size_t qi = 0; qi < m.queries.size(); ++qi) {
        bt.knn({m.queries.row(qi), 45}, 20, r);
        kd.knn({m.queries.row(qi), 45}, 20, r);
    }
    CHECK(r.begin() == before);
}

TEST_CASE_TEMPLATE("index: bad input is an s2m::error", Index, match::kdtree<>, match::box_tree<>) {
    std::vector<float> pts(30, 0.0f);
    const std::vector<float> two = {1.0f, 1.0f};
    CHECK_THROWS_AS(Index(match::dense_points<>(pts, 3), two), error);   // weight count
    const std::vector<float> negative = {1.0f, -1.0f, 1.0f};
    CHECK_THROWS_AS(Index(match::dense_points<>(pts, 3), negative), error);
    pts[7] = std::numeric_limits<float>::infinity();
    CHECK_THROWS_AS(Index(match::dense_points<>(pts, 3)), error);   // a point that is not finite
    pts[7] = 0.0f;
    const Index index(match::dense_points<>(pts, 3));
    match::knn_result r;
    CHECK_THROWS_AS(index.knn(two, 1, r), error);
    CHECK_THROWS_AS(match::box_tree<4>(match::dense_points<>(pts, 3)), error);   // fixed dimension mismatch
    CHECK_THROWS_AS(match::kdtree<4>(match::dense_points<>(pts, 3)), error);
}

namespace {
/// A point source that is not a row-major array: one vector per dimension.
struct columns {
    std::vector<std::vector<float>> values;
    std::size_t size() const { return values.empty() ? 0 : values[0].size(); }
    std::size_t dim() const { return values.size(); }
    float coord(std::size_t i, std::size_t d) const { return values[d][i]; }
};
static_assert(match::point_source<columns>);
}  // namespace

TEST_CASE_TEMPLATE("index built from an adaptor answers like one built from rows", Index, match::kdtree<>,
                   match::box_tree<>) {
    const auto m = bench::synthetic_motion(4000, 10, 45, 51);
    columns c;
    c.values.assign(45, std::vector<float>(m.set.size()));
    for (std::size_t i = 0; i < m.set.size(); ++i)
        for (std::size_t d = 0; d < 45; ++d) c.values[d][i] = m.set.row(i)[d];
    const Index from_rows(match::dense_points<>(m.set.points, 45), m.weights);
    const Index from_columns(c, m.weights);
    match::knn_result a, b;
    for (std::size_t qi = 0; qi < m.queries.size(); ++qi) {
        from_rows.knn({m.queries.row(qi), 45}, 5, a);
        from_columns.knn({m.queries.row(qi), 45}, 5, b);
        CHECK(std::equal(a.begin(), a.end(), b.begin(), b.end()));
    }
}
