#include "../test_util.hpp"

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/io/bvh.hpp>

#include <doctest/doctest.h>

using namespace s2m;

namespace {
bvh::document read_fixture(const std::string& name, double unit = 0.0) {
    bvh::read_options o;
    o.meters_per_unit = unit;
    return bvh::read_file(test::fixture("bvh/good/" + name), o);
}
quatd zxy_degrees(double z, double x, double y) {
    return euler_to_quaternion(vec3d(degrees_to_radians(z), degrees_to_radians(x), degrees_to_radians(y)),
                               *euler_order::parse("ZXY"));
}
double angle(const quatd& a, const quatd& b) { return a.angularDistance(b); }
}  // namespace

TEST_CASE("reads the hierarchy, motion and unit of a minimal take") {
    const auto d = read_fixture("minimal.bvh");
    CHECK(d.motion.name == "minimal");
    REQUIRE(d.skel.size() == 3);
    CHECK(d.skel.names == std::vector<std::string>{"Hips", "Spine", "Leg"});
    CHECK(d.skel.parents == std::vector<int>{-1, 0, 0});
    CHECK(d.meters_per_unit == 0.01);  // guessed: 115 units tall -> centimeters
    CHECK((d.skel.offsets[0] - vec3d(0, 0.9, 0)).norm() < 1e-15);
    CHECK((d.skel.offsets[2] - vec3d(0.1, -0.05, 0)).norm() < 1e-15);
    REQUIRE(d.skel.end_sites[1]);
    CHECK((*d.skel.end_sites[1] - vec3d(0, 0.2, 0)).norm() < 1e-15);
    CHECK_FALSE(d.skel.end_sites[0]);
    CHECK(d.channel_count() == 12);

    REQUIRE(d.motion.frame_count() == 3);
    CHECK(d.motion.frame_time == 0.0333333);
    CHECK(d.motion.fps() == 30.0);
    const auto f1 = d.motion.frame(1);
    CHECK((f1.translations[0] - vec3d(0.01, 0.91, 0.02)).norm() < 1e-15);
    CHECK(angle(f1.rotations[0], zxy_degrees(10, 20, 30)) < 1e-12);
    CHECK(angle(f1.rotations[1], zxy_degrees(-45, 5, 0)) < 1e-12);
    CHECK(angle(f1.rotations[2], zxy_degrees(0, 0, 90)) < 1e-12);
    // Joints without position channels keep their offset.
    CHECK((f1.translations[1] - d.skel.offsets[1]).norm() == 0.0);
    CHECK(d.motion.frame(0).rotations[0].isApprox(quatd::Identity()));
}

TEST_CASE("CRLF line ends and tabs read like LF and spaces") {
    const auto a = read_fixture("crlf_tabs.bvh", 0.01);
    const auto b = read_fixture("minimal.bvh", 0.01);
    REQUIRE(a.motion.frame_count() == 2);
    CHECK(a.skel.names == std::vector<std::string>{"Hips", "Spine"});
    for (std::size_t f = 0; f < 2; ++f)
        for (std::size_t j = 0; j < 2; ++j) {
            CHECK(angle(a.motion.frame(f).rotations[j], b.motion.frame(f).rotations[j]) < 1e-12);
            CHECK((a.motion.frame(f).translations[j] - b.motion.frame(f).translations[j]).norm() < 1e-15);
        }
}

TEST_CASE("number formats: exponents, leading dots, plus signs, and a 120 fps frame time") {
    const auto d = read_fixture("numbers.bvh", 1.0);
    CHECK(d.motion.frame_time == 0.0083333);
    CHECK(d.motion.fps() == 120.0);
    CHECK((d.skel.offsets[0] - vec3d(0, 90, 0)).norm() == 0.0);
    CHECK((d.skel.offsets[1] - vec3d(0, 10, 0)).norm() == 0.0);
    CHECK((*d.skel.end_sites[1] - vec3d(0, 20, 0)).norm() == 0.0);
    CHECK((d.motion.frame(0).translations[0] - vec3d(1.5e-07, 90, -2.5)).norm() == 0.0);
    CHECK(angle(d.motion.frame(0).rotations[0], zxy_degrees(0.5, -0.25, 3)) < 1e-12);
    CHECK(angle(d.motion.frame(1).rotations[1], zxy_degrees(359.5, -720, 100)) < 1e-12);
}

TEST_CASE("any channel order and any subset of channels") {
    const auto d = read_fixture("channel_orders.bvh", 1.0);
    REQUIRE(d.skel.size() == 7);
    const auto f = d.motion.frame(0);
    auto r = [](char a, double deg) {
        return axis_rotation(axis(a - 'X'), degrees_to_radians(deg));
    };
    // Root: rotations listed before positions; positions replace the OFFSET.
    CHECK(angle(f.rotations[0], r('X', 10) * r('Y', 20) * r('Z', 30)) < 1e-12);
    CHECK((f.translations[0] - vec3d(1, 2, 3)).norm() == 0.0);
    CHECK(angle(f.rotations[1], r('Y', 40) * r('X', 50) * r('Z', 60)) < 1e-12);
    CHECK(angle(f.rotations[2], r('Z', 70) * r('Y', -80) * r('X', 90)) < 1e-12);
    CHECK(angle(f.rotations[3], r('Z', 15) * r('X', 25)) < 1e-12);            // two channels
    CHECK((f.translations[4] - vec3d(0, 7, 0)).norm() == 0.0);                 // Yposition only
    CHECK(f.rotations[4].isApprox(quatd::Identity()));
    CHECK((f.translations[5] - d.skel.offsets[5]).norm() == 0.0);              // no channels
    CHECK(angle(f.rotations[6], r('Y', 33) * r('X', 1)) < 1e-12);              // mixed
    CHECK((f.translations[6] - vec3d(5, 2, -44)).norm() == 0.0);

    CHECK(d.channels[3].rotation_order()->name() == "ZXY");  // completed with the missing axis
    CHECK(d.channels[6].rotation_order()->name() == "YXZ");
    CHECK_FALSE(d.channels[4].rotation_order());
    CHECK(d.channels[4].has_position());
    CHECK(d.channels[0].completed().list.size() == 6);
}

TEST_CASE("several roots, names with spaces, a brace on the joint's line") {
    const auto d = read_fixture("two_roots.bvh");
    CHECK(d.skel.names == std::vector<std::string>{"Left Hand", "Left Finger", "Right Hand"});
    CHECK(d.skel.parents == std::vector<int>{-1, 0, -1});
    CHECK(d.motion.frame_count() == 1);
    CHECK(d.motion.fps() == 2.0);
}

TEST_CASE("a take with zero frames is valid") {
    const auto d = read_fixture("no_frames.bvh");
    CHECK(d.motion.frame_count() == 0);
    CHECK(d.skel.size() == 1);
}

TEST_CASE("reading from memory equals reading the file and the unit option is respected") {
    const auto path = test::fixture("bvh/good/minimal.bvh");
    const std::string text = io::read_file(path);
    const auto a = bvh::read(text, "minimal.bvh");
    const auto b = bvh::read_file(path);
    CHECK(a.motion.rotations.size() == b.motion.rotations.size());
    for (std::size_t i = 0; i < a.motion.rotations.size(); ++i) {
        CHECK(a.motion.rotations[i].isApprox(b.motion.rotations[i]));
        CHECK(a.motion.translations[i] == b.motion.translations[i]);
    }
    bvh::read_options meters;
    meters.meters_per_unit = 1.0;
    const auto m = bvh::read(text, "minimal.bvh", meters);
    CHECK(m.meters_per_unit == 1.0);
    CHECK((m.skel.offsets[0] - vec3d(0, 90, 0)).norm() == 0.0);
}

TEST_CASE("unit guess: meters, centimeters, inches from the skeleton's size") {
    skeleton s;
    s.add_joint("root", -1, vec3d(0, 100, 0));  // a root's offset is placement, not size
    s.add_joint("up", 0, vec3d(0, 0.9, 0));
    s.add_joint("down", 0, vec3d(0, -0.8, 0));
    CHECK(bvh::guess_meters_per_unit(s) == 1.0);
    for (auto& o : s.offsets) o *= 100;
    CHECK(bvh::guess_meters_per_unit(s) == 0.01);
    for (auto& o : s.offsets) o *= 1.0 / 100 / 0.0254;
    CHECK(bvh::guess_meters_per_unit(s) == 0.0254);
}
