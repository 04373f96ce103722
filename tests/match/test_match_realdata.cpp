// The matcher's index against brute force on the benchmark's real set (bench/match_real_data.hpp):
// every non-test take of Bandai ds1 + ds2 (327k frames x 45 features), queries from the test takes,
// pose of one frame with trajectory of another, k = 1 and 5, with and without the clip-end exclusion.
#include <s2m/match/box_tree.hpp>
#include <s2m/match/brute_force.hpp>
#include <s2m/match/kdtree.hpp>

#include "../../bench/match_real_data.hpp"
#include "../test_util.hpp"
#include "match_check.hpp"

#include <doctest/doctest.h>

using namespace s2m;

TEST_CASE("box_tree and kdtree equal brute force on the full Bandai set with test-take queries") {
    if (test::bandai_data_dir(1).empty() || test::bandai_data_dir(2).empty()) {
        MESSAGE("Bandai takes not unpacked: skipped");
        return;
    }
    const auto real = bench::load_real_match_set(S2M_UNPACK_DIR, 300, 11);
    REQUIRE(real.n > 300000);
    bench::point_set set;
    set.dim = real.dim;
    set.points = real.points;
    const match::dense_points<> points(set.points, set.dim);
    const match::brute_force<> bf(points);
    const match::box_tree<> tree(points);
    const match::kdtree<> kd(points);
    auto clip_end = [&](std::uint32_t i) { return real.excluded[i] != 0; };
    match::knn_result got, ref;
    for (std::size_t qi = 0; qi < real.queries; ++qi) {
        const std::span<const float> q(real.query_points.data() + qi * real.dim, real.dim);
        const std::string what = "query " + std::to_string(qi);
        for (std::size_t k : {1u, 5u}) {
            test::compare_query(tree, bf, set, {}, q, k, got, ref, match::no_exclusion{}, what);
            test::compare_query(tree, bf, set, {}, q, k, got, ref, clip_end, what + " excluding clip ends");
        }
        if (qi < 50) test::compare_query(kd, bf, set, {}, q, 1, got, ref, clip_end, what + " kdtree");
    }
}
