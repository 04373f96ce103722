#include "../test_util.hpp"
#include "bvh_compare.hpp"

#include <s2m/io/bvh.hpp>

#include <doctest/doctest.h>

#include <sstream>

using namespace s2m;

namespace {
bvh::document round_trip(const bvh::document& d) {
    return bvh::read(bvh::write(d), "written.bvh", {d.meters_per_unit});
}
}  // namespace

TEST_CASE("write then read gives back the forward kinematics of every good fixture") {
    for (const auto& path : test::files_with_extension(test::fixture("bvh/good"), ".bvh")) {
        CAPTURE(path.filename().string());
        const auto d = bvh::read_file(path);
        const auto e = round_trip(d);
        CHECK(e.skel.names == d.skel.names);
        CHECK(e.skel.parents == d.skel.parents);
        CHECK(e.motion.frame_count() == d.motion.frame_count());
        CHECK(e.motion.frame_time == d.motion.frame_time);
        CHECK(test::max_fk_difference_in_file_units(d, e) <= 1e-4);
        for (std::size_t j = 0; j < d.skel.size(); ++j) {
            CHECK((e.skel.offsets[j] - d.skel.offsets[j]).norm() / d.meters_per_unit < 1e-6);
            CHECK(e.skel.end_sites[j].has_value() == d.skel.end_sites[j].has_value());
        }
    }
}

TEST_CASE("the written layout is the input's completed and the output is deterministic") {
    const auto d = bvh::read_file(test::fixture("bvh/good/channel_orders.bvh"), {1.0});
    const std::string text = bvh::write(d);
    CHECK(text == bvh::write(d));
    const auto e = bvh::read(text, "w.bvh", {1.0});
    for (std::size_t j = 0; j < d.skel.size(); ++j) CHECK(e.channels[j].list == d.channels[j].completed().list);
    // Root: positions first, then its rotation order XYZ.
    CHECK(text.find("CHANNELS 6 Xposition Yposition Zposition Xrotation Yrotation Zrotation") != std::string::npos);
    CHECK(text.find("CHANNELS 0") != std::string::npos);  // joint E keeps no channels
}

TEST_CASE("lengths are written in the document's unit") {
    auto d = bvh::read_file(test::fixture("bvh/good/minimal.bvh"));
    REQUIRE(d.meters_per_unit == 0.01);
    CHECK(bvh::write(d).find("OFFSET 0 90 0") != std::string::npos);
    d.meters_per_unit = 1.0;
    CHECK(bvh::write(d).find("OFFSET 0 0.9 0") != std::string::npos);
}

TEST_CASE("Euler curves stay continuous across full turns") {
    skeleton s;
    s.add_joint("root", -1, vec3d::Zero());
    clip c;
    c.frame_time = 1.0 / 30;
    c.joint_count = 1;
    for (int f = 0; f < 100; ++f) {
        c.rotations.push_back(axis_rotation(axis::y, degrees_to_radians(10.0 * f)));
        c.translations.push_back(vec3d::Zero());
    }
    const auto layout = bvh::default_channels(s);
    const std::string text = bvh::write(s, c, layout);
    std::istringstream in(text.substr(text.find("Frame Time:")));
    std::string line;
    std::getline(in, line);
    double previous_y = 0;
    for (int f = 0; f < 100; ++f) {
        double x, y, z, rz, rx, ry;
        REQUIRE(static_cast<bool>(in >> x >> y >> z >> rz >> rx >> ry));
        CHECK(ry == doctest::Approx(10.0 * f).epsilon(1e-6));
        if (f) CHECK(std::abs(ry - previous_y) < 10.001);
        previous_y = ry;
    }
}

TEST_CASE("default_channels: positions on roots and animated joints, three rotations everywhere") {
    skeleton s;
    s.add_joint("a", -1, vec3d::Zero());
    s.add_joint("b", 0, vec3d::Zero());
    s.add_joint("c", 1, vec3d::Zero());
    const auto l = bvh::default_channels(s, *euler_order::parse("XYZ"), {false, true, false});
    CHECK(l[0].list.size() == 6);
    CHECK(l[1].list.size() == 6);
    CHECK(l[2].list.size() == 3);
    CHECK(l[2].rotation_order()->name() == "XYZ");
}

TEST_CASE("the writer rejects a layout or clip of the wrong size") {
    const auto d = bvh::read_file(test::fixture("bvh/good/minimal.bvh"));
    std::vector<bvh::joint_channels> short_layout(d.channels.begin(), d.channels.end() - 1);
    CHECK_THROWS_AS(bvh::write(d.skel, d.motion, short_layout), s2m::error);
    clip wrong = d.motion;
    wrong.joint_count = 2;
    CHECK_THROWS_AS(bvh::write(d.skel, wrong, d.channels), s2m::error);
}

TEST_CASE("write_file is atomic: no file under the final name when writing fails") {
    const auto d = bvh::read_file(test::fixture("bvh/good/minimal.bvh"));
    const auto bad = std::filesystem::path("/nonexistent-dir-s2m") / "x.bvh";
    CHECK_THROWS_AS(bvh::write_file(bad, d), s2m::error);
    CHECK_FALSE(std::filesystem::exists(bad));
}
