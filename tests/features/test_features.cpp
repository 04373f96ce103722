#include <s2m/core/euler.hpp>
#include <s2m/features/contacts.hpp>
#include <s2m/features/kinematics.hpp>
#include <s2m/features/layout.hpp>
#include <s2m/features/normalizer.hpp>

#include <doctest/doctest.h>

#include <random>

using namespace s2m;

namespace {
// A Bandai-named skeleton: Hips at the root (facing its +Z), feet, head and hands below/above it.
skeleton bandai_like() {
    skeleton s;
    const int hips = int(s.add_joint("Hips", -1, vec3d(0, 0.9, 0)));
    s.add_joint("Head", hips, vec3d(0, 0.6, 0));
    s.add_joint("Hand_L", hips, vec3d(0.4, 0.1, 0));
    s.add_joint("Hand_R", hips, vec3d(-0.4, 0.1, 0));
    s.add_joint("Foot_L", hips, vec3d(0.1, -0.8, 0));
    s.add_joint("Toes_L", 4, vec3d(0, -0.06, 0.1));
    s.add_joint("Foot_R", hips, vec3d(-0.1, -0.8, 0));
    s.add_joint("Toes_R", 6, vec3d(0, -0.06, 0.1));
    return s;
}

// Walks in a straight line at `speed` m/s along the heading `yaw`, starting at `start`.
clip straight_walk(const skeleton& s, double yaw, double speed, vec2d start, std::size_t frames = 60) {
    clip c;
    c.frame_time = 1.0 / 30;
    c.resize(frames, s.size());
    const vec3d dir(std::sin(yaw), 0, std::cos(yaw));
    for (std::size_t f = 0; f < frames; ++f) {
        auto t = c.translations_at(f);
        for (std::size_t j = 0; j < s.size(); ++j) t[j] = s.offsets[j];
        t[0] = vec3d(start.x(), 0.9, start.y()) + dir * (speed * double(f) / 30.0);
        c.rotations_at(f)[0] = axis_rotation(axis::y, yaw);
    }
    return c;
}
}  // namespace

TEST_CASE("the default layout is the paper's: lower body 15, upper body 18, trajectory 12") {
    const skeleton s = bandai_like();
    const feature_layout l = default_feature_layout(s);
    REQUIRE(l.groups.size() == 3);
    CHECK(l.groups[0].dimension() == 15);
    CHECK(l.groups[1].dimension() == 18);
    CHECK(l.groups[2].dimension() == 12);
    CHECK(l.dimension() == 45);
    CHECK(l.offset(2) == 33);
    CHECK(l.group_of(14) == 0);
    CHECK(l.group_of(15) == 1);
    CHECK(l.group_of(44) == 2);
    CHECK(l.horizon() == 30);
    skeleton other;
    other.add_joint("root", -1, vec3d::Zero());
    CHECK_THROWS_WITH_AS(default_feature_layout(other), doctest::Contains("no joint for the role 'Foot_L' (tried Foot_L, LeftFoot, LeftAnkle"), s2m::error);
}

TEST_CASE("joint roles are found under the names of common skeletons") {
    skeleton cmu;
    for (const char* n : {"Hips", "LeftAnkle", "LeftToe", "RightAnkle", "RightToe", "Head", "LeftWrist", "lhand", "RightWrist", "rhand"})
        cmu.add_joint(n, cmu.empty() ? -1 : 0, vec3d::Zero());
    CHECK(find_joint(cmu, joint_role::foot_left) == cmu.find("LeftAnkle"));
    CHECK(find_joint(cmu, joint_role::toes_right) == cmu.find("RightToe"));
    CHECK(find_joint(cmu, joint_role::hand_left) == cmu.find("lhand"));  // preferred over the wrist
    CHECK(find_joint(cmu, joint_role::hips) == 0);
    CHECK(default_feature_layout(cmu).dimension() == 45);
    skeleton mixamo;
    mixamo.add_joint("mixamorig:Hips", -1, vec3d::Zero());
    mixamo.add_joint("mixamorig:LeftFoot", 0, vec3d::Zero());
    CHECK(find_joint(mixamo, joint_role::foot_left) == 1);
    CHECK(find_joint(mixamo, joint_role::hips) == 0);
    CHECK_FALSE(find_joint(mixamo, joint_role::head));
}

TEST_CASE("features are in the character frame: the same walk in any place and direction gives the same features") {
    const skeleton s = bandai_like();
    const feature_layout l = default_feature_layout(s);
    const layout_extractor ex{&l};
    std::vector<float> a(l.dimension()), b(l.dimension());
    clip_kinematics ka, kb;
    ka.compute(s, straight_walk(s, 0.0, 1.2, vec2d(0, 0)), {0, vec3d::UnitZ()});
    kb.compute(s, straight_walk(s, 2.1, 1.2, vec2d(5, -3)), {0, vec3d::UnitZ()});
    for (std::size_t f : {std::size_t(0), std::size_t(10), std::size_t(25)}) {
        ex.extract(ka, f, a);
        ex.extract(kb, f, b);
        for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k] == doctest::Approx(b[k]).epsilon(1e-5).scale(1));
    }
    // Walking ahead at 1.2 m/s: Hips velocity (0, 0, 1.2); the path 10/20/30 frames ahead is
    // 0.4/0.8/1.2 m straight ahead, still facing ahead.
    ex.extract(ka, 10, a);
    CHECK(a[12] == doctest::Approx(0.0).scale(1));
    CHECK(a[14] == doctest::Approx(1.2));
    const std::size_t t = l.offset(2);
    for (int i = 0; i < 3; ++i) {
        CHECK(a[t + 2 * i] == doctest::Approx(0.0).scale(1));
        CHECK(a[t + 2 * i + 1] == doctest::Approx(0.4 * (i + 1)));
        CHECK(a[t + 6 + 2 * i] == doctest::Approx(0.0).scale(1));
        CHECK(a[t + 6 + 2 * i + 1] == doctest::Approx(1.0));
    }
    // Positions: the left foot is on the character's left (+X of the character frame) and low.
    CHECK(a[0] == doctest::Approx(0.1));
    CHECK(a[1] == doctest::Approx(0.1));
    // Near the end of the clip the future is the last frame's.
    ex.extract(ka, 59, a);
    CHECK(a[t + 1] == doctest::Approx(0.0).scale(1));
}

TEST_CASE("normalizer: z-score per dimension times the group weight, constant dimensions kept finite") {
    feature_layout l;
    l.groups.push_back({"a", {{feature_term_kind::future_position, 1}}, 2.0f});
    l.groups.push_back({"b", {{feature_term_kind::future_position, 2}}, 0.5f});
    std::mt19937 rng(5);
    std::normal_distribution<float> n(3, 4);
    std::vector<float> rows;
    for (int i = 0; i < 2000; ++i) rows.insert(rows.end(), {n(rng), 10 * n(rng), 7.0f, n(rng)});
    feature_normalizer z;
    z.fit(rows, l);
    std::vector<double> mean(4, 0), sq(4, 0);
    std::vector<float> out(4);
    for (int i = 0; i < 2000; ++i) {
        z.apply(std::span<const float>(rows).subspan(std::size_t(i) * 4, 4), out);
        for (int k = 0; k < 4; ++k) mean[std::size_t(k)] += out[std::size_t(k)], sq[std::size_t(k)] += out[std::size_t(k)] * out[std::size_t(k)];
    }
    const double weight[4] = {2, 2, 0.5, 0.5};
    for (std::size_t k = 0; k < 4; ++k) {
        CHECK(mean[k] / 2000 == doctest::Approx(0.0).scale(1).epsilon(1e-4));
        if (k != 2) CHECK(std::sqrt(sq[k] / 2000) == doctest::Approx(weight[k]).epsilon(1e-3));
    }
    CHECK(z.scale[2] == doctest::Approx(0.5));  // constant: std taken as 1

    feature_normalizer g;
    g.fit(rows, l, feature_normalizer::scaling::per_group);
    // One scale for the whole group: the group's internal proportions are kept.
    CHECK(g.scale[0] == doctest::Approx(g.scale[1]));
}

TEST_CASE("contacts: a still foot on the floor touches it, a lifted or moving one does not") {
    const skeleton s = bandai_like();
    const auto rule = contact_rule::for_skeleton(s);
    clip c = straight_walk(s, 0.0, 0.0, vec2d(0, 0), 10);
    // Standing: Foot joints at 0.1 m, Toes at 0.04 m.
    for (std::size_t f = 0; f < 10; ++f) c.translations_at(f)[0].y() = 0.9;
    clip_kinematics k;
    k.compute(s, c, {0, vec3d::UnitZ()});
    std::vector<std::uint8_t> bits(10);
    detect_contacts(k, rule, bits);
    for (auto b : bits) CHECK(b == 0xF);
    // Lift the whole body 0.3 m: nothing touches.
    for (std::size_t f = 0; f < 10; ++f) c.translations_at(f)[0].y() = 1.2;
    k.compute(s, c, {0, vec3d::UnitZ()});
    detect_contacts(k, rule, bits);
    for (auto b : bits) CHECK(b == 0);
    // Low but sliding at 1.5 m/s: nothing touches.
    c = straight_walk(s, 0.0, 1.5, vec2d(0, 0), 10);
    k.compute(s, c, {0, vec3d::UnitZ()});
    detect_contacts(k, rule, bits);
    for (auto b : bits) CHECK(b == 0);
}
