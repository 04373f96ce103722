// A database built from every ds1 take keeps their motion: after the file's quantisation, FK
// positions are within 0.5 cm of the BVH takes' (the bound), and contacts look right.
#include "../test_util.hpp"

#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_builder.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/io/bvh.hpp>

#include <doctest/doctest.h>

using namespace s2m;

TEST_CASE("a database of every ds1 take round-trips through its file within 0.5 cm of the takes") {
    const auto takes = test::files_with_extension(test::ds1_data_dir(), ".bvh");
    if (takes.empty()) {
        MESSAGE("ds1 not available; skipped");
        return;
    }
    database_builder b;
    std::vector<bvh::document> docs;
    for (const auto& t : takes) {
        docs.push_back(bvh::read_file(t));
        b.add(docs.back(), *bandai::labels_from_name(t.stem().string()), t.string());
    }
    const motion_database built = b.finish("ds1");
    const motion_database db = load_database(serialize_database(built), "ds1.s2mdb");
    REQUIRE(db.clips.size() == 174);
    CHECK(db.frame_count() == 31914);
    CHECK(db.translated_joints.size() == 2);  // joint_Root (a root) and Hips

    double worst = 0, sum = 0;
    std::size_t n = 0, standing = 0, standing_toes_down = 0, run_frames = 0, run_flight = 0;
    pose<double> p;
    std::vector<quatd> ra(22), rb(22);
    std::vector<vec3d> pa(22), pb(22);
    for (std::size_t c = 0; c < docs.size(); ++c) {
        const auto& d = docs[c];
        for (std::size_t f = 0; f < d.motion.frame_count(); ++f) {
            db.pose_at(db.clips[c].first_frame + f, p);
            forward_kinematics<double>(d.skel, d.motion.frame(f), ra, pa);
            forward_kinematics<double>(db.skel, p, rb, pb);
            for (std::size_t j = 0; j < 22; ++j) {
                const double e = (pa[j] - pb[j]).norm();
                worst = std::max(worst, e), sum += e, ++n;
            }
        }
        // Contacts. Standing (both Toes joints under 5 cm/s, as in the BVH tests): the lower toe
        // touches (the other may be held up still).
        // Running: some frames touch nothing (flight).
        const auto g = global_positions(d.skel, d.motion);
        const std::size_t tl = d.skel.index_of("Toes_L"), tr = d.skel.index_of("Toes_R");
        for (std::size_t f = 1; f < d.motion.frame_count(); ++f) {
            const double vl = (g[f * 22 + tl] - g[(f - 1) * 22 + tl]).norm() / d.motion.frame_time;
            const double vr = (g[f * 22 + tr] - g[(f - 1) * 22 + tr]).norm() / d.motion.frame_time;
            const std::uint8_t bits = db.contacts[db.clips[c].first_frame + f];
            if (vl < 0.05 && vr < 0.05) ++standing, standing_toes_down += (bits & 0b1010) != 0;
            if (db.clips[c].labels.content == "run") ++run_frames, run_flight += bits == 0;
        }
    }
    MESSAGE("FK difference database vs takes: worst " << worst * 100 << " cm, mean " << sum / double(n) * 100 << " cm");
    CHECK(worst < 0.005);
    MESSAGE("standing frames with a toe down: " << standing_toes_down << " of " << standing
                                                     << "; running frames in flight: " << run_flight << " of " << run_frames);
    CHECK(standing > 5000);
    CHECK(standing_toes_down == standing);
    CHECK(run_flight > run_frames / 20);
    CHECK(run_flight < run_frames / 2);
}
