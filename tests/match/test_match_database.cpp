// The indices against brute force on real motion features: the default database (65k frames of Bandai
// ds1 + ds2, 45 normalised features), queried like a controller (one frame's pose with another frame's
// trajectory, slightly perturbed so that queries are not database rows), k = 1, 5 and 20, with the
// matcher's exclusion (clip ends and a window around the current frame) and without.
#include <s2m/db/database_file.hpp>
#include <s2m/db/frame_filter.hpp>
#include <s2m/match/box_tree.hpp>
#include <s2m/match/brute_force.hpp>
#include <s2m/match/kdtree.hpp>

#include "match_check.hpp"

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <filesystem>

using namespace s2m;

namespace {

const motion_database& default_db() {
    static const motion_database db = load_database_file(test::repo_data("default.s2mdb"));
    return db;
}

bench::point_set controller_queries(const motion_database& db, std::size_t count, std::uint64_t seed) {
    bench::rng r(seed);
    const std::size_t dim = db.feature_dimension(), pose = db.layout.offset(2);
    bench::point_set q;
    q.dim = dim;
    q.points.resize(count * dim);
    for (std::size_t i = 0; i < count; ++i) {
        const float* a = db.normalized.data() + r.below(db.frame_count()) * dim;
        const float* b = db.normalized.data() + r.below(db.frame_count()) * dim;
        for (std::size_t d = 0; d < dim; ++d)
            q.points[i * dim + d] = (d < pose ? a[d] : b[d]) + static_cast<float>(0.05 * r.normal());
    }
    return q;
}

}  // namespace

TEST_CASE_TEMPLATE("index equals brute force on the default database's features", Index, match::kdtree<>,
                   match::box_tree<>) {
    const motion_database& db = default_db();
    bench::point_set set;
    set.dim = db.feature_dimension();
    set.points = db.normalized;
    const match::dense_points<> points(set.points, set.dim);
    const Index index(points);
    const match::brute_force<> bf(points);
    const auto queries = controller_queries(db, 60, 7);
    frame_filter filter(db);
    match::knn_result got, ref;
    for (std::size_t qi = 0; qi < queries.size(); ++qi) {
        const std::span<const float> q(queries.row(qi), set.dim);
        for (std::size_t k : {1u, 5u, 20u}) {
            test::compare_query(index, bf, set, {}, q, k, got, ref, match::no_exclusion{},
                                "query " + std::to_string(qi));
            filter.set_current(static_cast<std::uint32_t>((qi * 7919) % db.frame_count()), 10);
            test::compare_query(index, bf, set, {}, q, k, got, ref, std::cref(filter),
                                "excluding, query " + std::to_string(qi));
        }
    }
}
