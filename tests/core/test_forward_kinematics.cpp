#include <s2m/core/euler.hpp>
#include <s2m/core/forward_kinematics.hpp>

#include <doctest/doctest.h>

#include <vector>

using namespace s2m;

namespace {
// Root at (0, 1, 0), a 0.5 m bone up, then a 0.3 m bone along +X with an end site 0.1 further.
skeleton arm() {
    skeleton s;
    s.add_joint("root", -1, vec3d(0, 1, 0));
    s.add_joint("upper", 0, vec3d(0, 0.5, 0));
    s.add_joint("lower", 1, vec3d(0.3, 0, 0));
    s.end_sites[2] = vec3d(0.1, 0, 0);
    return s;
}
}  // namespace

TEST_CASE("forward kinematics of the rest pose sums offsets") {
    const skeleton s = arm();
    const pose<double> rest = pose<double>::rest(s);
    std::vector<quatd> gr(3);
    std::vector<vec3d> gp(3);
    forward_kinematics<double>(s, rest, gr, gp);
    CHECK((gp[0] - vec3d(0, 1, 0)).norm() < 1e-15);
    CHECK((gp[1] - vec3d(0, 1.5, 0)).norm() < 1e-15);
    CHECK((gp[2] - vec3d(0.3, 1.5, 0)).norm() < 1e-15);
}

TEST_CASE("forward kinematics applies parent rotations to child offsets") {
    const skeleton s = arm();
    pose<double> p = pose<double>::rest(s);
    // Turn the upper joint a quarter about +Y: the lower bone (+X) now points to -Z.
    p.rotations[1] = axis_rotation(axis::y, pi_v<double> / 2);
    // And the root a quarter about +Z: everything above it tips toward -X.
    p.rotations[0] = axis_rotation(axis::z, pi_v<double> / 2);
    std::vector<quatd> gr(3);
    std::vector<vec3d> gp(3);
    forward_kinematics<double>(s, p, gr, gp);
    CHECK((gp[1] - vec3d(-0.5, 1, 0)).norm() < 1e-12);
    // Root turn maps +Y -> -X and keeps Z; upper turn maps +X -> -Z.
    CHECK((gp[2] - vec3d(-0.5, 1, -0.3)).norm() < 1e-12);
    std::vector<vec3d> tips;
    end_site_positions<double>(s, gr, gp, tips);
    REQUIRE(tips.size() == 1);
    CHECK((tips[0] - vec3d(-0.5, 1, -0.4)).norm() < 1e-12);
}

TEST_CASE("global_positions runs FK for every frame of a clip, in float too") {
    const skeleton s = arm();
    basic_clip<float> c;
    c.resize(4, s.size());
    for (std::size_t f = 0; f < 4; ++f) {
        for (std::size_t j = 0; j < s.size(); ++j) c.translations_at(f)[j] = s.offsets[j].cast<float>();
        c.translations_at(f)[0].x() = float(f);
    }
    const auto g = global_positions(s, c);
    REQUIRE(g.size() == 12);
    for (std::size_t f = 0; f < 4; ++f) CHECK(g[f * 3 + 2].x() == doctest::Approx(0.3 + double(f)));
}
