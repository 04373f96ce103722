// Real motion capture: every Bandai ds1 take (when ../shared/data/bandai/ds1.tar.xz exists; the
// unpack_ds1 ctest fixture unpacks it into the build tree) and the three CMU takes.
#include "../test_util.hpp"
#include "bvh_compare.hpp"

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/io/bvh.hpp>

#include <doctest/doctest.h>

using namespace s2m;

namespace {
const std::vector<std::string> bandai_joints = {
    "joint_Root", "Hips",       "Spine",      "Chest",      "Neck",       "Head",        "Shoulder_L", "UpperArm_L",
    "LowerArm_L", "Hand_L",     "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R",      "UpperLeg_L", "LowerLeg_L",
    "Foot_L",     "Toes_L",     "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};

std::vector<std::filesystem::path> cmu_takes() {
    return test::files_with_extension(test::shared_dir() / "data" / "cmu-sample", ".bvh");
}
}  // namespace

TEST_CASE("every Bandai ds1 take reads: 174 takes, 31,914 frames, one skeleton, centimeters, 30 fps") {
    const auto takes = test::files_with_extension(test::ds1_data_dir(), ".bvh");
    if (takes.empty()) {
        MESSAGE("ds1 not available; skipped");
        return;
    }
    CHECK(takes.size() == 174);
    std::size_t frames = 0;
    skeleton first;
    for (const auto& path : takes) {
        CAPTURE(path.filename().string());
        const auto d = bvh::read_file(path);
        frames += d.motion.frame_count();
        CHECK(d.skel.names.size() == 22);
        CHECK(d.channel_count() == 132);
        CHECK(d.meters_per_unit == 0.01);
        CHECK(d.motion.fps() == 30.0);
        if (first.empty()) first = d.skel;
        CHECK(d.skel.same_hierarchy(first));
    }
    CHECK(first.names == bandai_joints);
    CHECK(frames == 31914);
}

TEST_CASE("Bandai ds1: in standing frames the lowest Toes joint is 0 to 8 cm above the floor") {
    const auto takes = test::files_with_extension(test::ds1_data_dir(), ".bvh");
    if (takes.empty()) return;
    std::size_t standing = 0, outside = 0;
    double lowest = 1e9, highest = -1e9;
    for (const auto& path : takes) {
        const auto d = bvh::read_file(path);
        const std::size_t n = d.skel.size(), tl = d.skel.index_of("Toes_L"), tr = d.skel.index_of("Toes_R");
        const auto p = global_positions(d.skel, d.motion);
        for (std::size_t f = 1; f < d.motion.frame_count(); ++f) {
            // Standing: both toes still (under 5 cm/s).
            const double vl = (p[f * n + tl] - p[(f - 1) * n + tl]).norm() / d.motion.frame_time;
            const double vr = (p[f * n + tr] - p[(f - 1) * n + tr]).norm() / d.motion.frame_time;
            if (vl >= 0.05 || vr >= 0.05) continue;
            ++standing;
            const double h = std::min(p[f * n + tl].y(), p[f * n + tr].y());
            lowest = std::min(lowest, h), highest = std::max(highest, h);
            if (h < 0.0 || h > 0.08) ++outside;
        }
    }
    MESSAGE("standing frames: " << standing << ", lowest toe from " << lowest << " to " << highest << " m");
    CHECK(standing > 5000);
    CHECK(outside == 0);
}

TEST_CASE("Bandai ds1: write then read keeps FK within 1e-4 cm for every take") {
    const auto takes = test::files_with_extension(test::ds1_data_dir(), ".bvh");
    if (takes.empty()) return;
    double worst = 0;
    for (const auto& path : takes) {
        const auto d = bvh::read_file(path);
        const auto e = bvh::read(bvh::write(d), "written.bvh", {d.meters_per_unit});
        const double err = test::max_fk_difference_in_file_units(d, e);
        CAPTURE(path.filename().string());
        CHECK(err <= 1e-4);
        worst = std::max(worst, err);
    }
    MESSAGE("worst FK difference: " << worst << " cm");
}

TEST_CASE("the CMU takes read (31 joints, 120 fps, CMU units) and round-trip") {
    const auto takes = cmu_takes();
    if (takes.empty()) {
        MESSAGE("../shared/data/cmu-sample not available; skipped");
        return;
    }
    CHECK(takes.size() == 3);
    for (const auto& path : takes) {
        CAPTURE(path.filename().string());
        const auto d = bvh::read_file(path);
        CHECK(d.skel.size() == 31);
        CHECK(d.skel.names[0] == "Hips");
        CHECK(d.motion.fps() == 120.0);
        CHECK(d.meters_per_unit == doctest::Approx(0.0254 / 0.45));
        CHECK(d.motion.frame_count() > 100);
        const auto e = bvh::read(bvh::write(d), "written.bvh", {d.meters_per_unit});
        CHECK(test::max_fk_difference_in_file_units(d, e) <= 1e-4);
        // The unit guess gives a human: at the first frame the top of the head (an end site) is
        // 1.2 to 2.1 m above the lowest point, which is near the floor.
        std::vector<quatd> r(d.skel.size());
        std::vector<vec3d> p(d.skel.size()), tips;
        forward_kinematics<double>(d.skel, d.motion.frame(0), r, p);
        end_site_positions<double>(d.skel, r, p, tips);
        double lo = 1e9, hi = -1e9;
        for (const auto* set : {&p, &tips})
            for (const auto& v : *set) lo = std::min(lo, v.y()), hi = std::max(hi, v.y());
        CHECK(hi - lo > 1.2);
        CHECK(hi - lo < 2.1);
        CHECK(lo > -0.05);
        CHECK(lo < 0.15);
    }
}

TEST_CASE("s2m convert's outputs of every ds1 and CMU take match their inputs within 1e-4 of the unit") {
    const std::filesystem::path out_dir = std::filesystem::path(S2M_UNPACK_DIR).parent_path() / "converted";
    std::vector<std::filesystem::path> inputs = test::files_with_extension(test::ds1_data_dir(), ".bvh");
    for (const auto& p : cmu_takes()) inputs.push_back(p);
    std::size_t checked = 0;
    double worst = 0;
    for (const auto& in : inputs) {
        const auto out = out_dir / in.filename();
        if (!std::filesystem::exists(out)) continue;  // not converted in this build (e.g. WebAssembly)
        CAPTURE(in.filename().string());
        const auto a = bvh::read_file(in);
        const auto b = bvh::read_file(out);
        CHECK(b.meters_per_unit == a.meters_per_unit);
        const double err = test::max_fk_difference_in_file_units(a, b);
        CHECK(err <= 1e-4);
        worst = std::max(worst, err);
        ++checked;
    }
    MESSAGE("checked " << checked << " converted takes; worst FK difference " << worst << " file units");
    if (checked) CHECK(checked == inputs.size());
}
