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

namespace {
// Reads every take of archive dsN and checks what its README promises; returns the skeleton.
skeleton check_bandai_archive(int n, std::size_t expected_takes, std::size_t expected_frames) {
    const auto takes = test::files_with_extension(test::bandai_data_dir(n), ".bvh");
    skeleton first;
    if (takes.empty()) {
        MESSAGE("ds" << n << " not available; skipped");
        return first;
    }
    CHECK(takes.size() == expected_takes);
    std::size_t frames = 0, standing = 0, outside = 0;
    double lowest = 1e9, highest = -1e9;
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

        // Standing frames: both toes still (under 5 cm/s); the lowest toe is 0 to 8 cm up.
        const std::size_t nj = d.skel.size(), tl = d.skel.index_of("Toes_L"), tr = d.skel.index_of("Toes_R");
        const auto p = global_positions(d.skel, d.motion);
        for (std::size_t f = 1; f < d.motion.frame_count(); ++f) {
            const double vl = (p[f * nj + tl] - p[(f - 1) * nj + tl]).norm() / d.motion.frame_time;
            const double vr = (p[f * nj + tr] - p[(f - 1) * nj + tr]).norm() / d.motion.frame_time;
            if (vl >= 0.05 || vr >= 0.05) continue;
            ++standing;
            const double h = std::min(p[f * nj + tl].y(), p[f * nj + tr].y());
            lowest = std::min(lowest, h), highest = std::max(highest, h);
            if (h < 0.0 || h > 0.08) ++outside;
        }
    }
    CHECK(frames == expected_frames);
    MESSAGE("ds" << n << ": " << takes.size() << " takes, " << frames << " frames; " << standing
                 << " standing frames, lowest toe from " << lowest << " to " << highest << " m");
    CHECK(standing > frames / 10);
    CHECK(outside == 0);
    return first;
}
}  // namespace

// ds1: 174 takes and 31,914 frames; ds2: 2,902 takes and 384,931 frames (data README).
TEST_CASE("every Bandai take of ds1 and ds2 reads: one skeleton in centimeters at 30 fps with the toes on the floor when standing") {
    const skeleton s1 = check_bandai_archive(1, 174, 31914);
    if (!s1.empty()) CHECK(s1.names == bandai_joints);
    const skeleton s2 = check_bandai_archive(2, 2902, 384931);
    if (!s1.empty() && !s2.empty()) CHECK(s1.same_hierarchy(s2));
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

TEST_CASE("the CMU takes read as 31 joints at 120 fps in CMU units and round-trip") {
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
