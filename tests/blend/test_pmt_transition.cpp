// The transition network on poses (blend/pmt_transition.hpp) against the training code: the fixture
// (tools/train/make_transition_fixture.py) holds a random-weight network with the real state layout,
// a window of a repeat-test Bandai take, the input windows.py builds from it and the frames model.py
// generates, back in world space. Same input within 1e-4, same frames within 1e-4.
#include <s2m/blend/pmt_transition.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace s2m;
using s2m::nn::safetensors;

namespace {

struct fixture_window {
    skeleton sk;
    std::vector<quatd> rot;
    std::vector<vec3d> trans;
    std::size_t frames = 0;
};

// The layout's skeleton (Hips root), optionally under an extra root joint that translates.
fixture_window window_from_fixture(const safetensors& weights, const safetensors& c, bool extra_root) {
    const auto layout = nlohmann::json::parse(*weights.metadata("state_layout"));
    fixture_window w;
    const std::size_t shift = extra_root ? 1 : 0;
    if (extra_root) w.sk.add_joint("joint_Root", -1, vec3d::Zero());
    for (std::size_t k = 0; k < layout["joints"].size(); ++k) {
        const auto& o = layout["offsets_m"][k];
        const int parent = layout["parents"][k].get<int>();
        w.sk.add_joint(layout["joints"][k].get<std::string>(), parent < 0 ? (extra_root ? 0 : -1) : parent + int(shift),
                       vec3d(o[0].get<double>(), o[1].get<double>(), o[2].get<double>()));
    }
    const auto q = c.values("window_quats");
    const auto h = c.values("window_hips");
    const std::size_t J = layout["joints"].size();
    w.frames = h.size() / 3;
    const vec3d root_offset(0.5, 0.0, -0.25);
    for (std::size_t f = 0; f < w.frames; ++f) {
        if (extra_root) {
            w.rot.push_back(quatd::Identity());
            w.trans.push_back(root_offset);
        }
        for (std::size_t k = 0; k < J; ++k) {
            const float* v = &q[(f * J + k) * 4];
            w.rot.push_back(quatd(v[0], v[1], v[2], v[3]));
            const vec3d hips(h[f * 3], h[f * 3 + 1], h[f * 3 + 2]);
            w.trans.push_back(k == 0 ? hips - (extra_root ? root_offset : vec3d::Zero()) : w.sk.offsets[k + shift]);
        }
    }
    return w;
}

void check_against_fixture(bool extra_root) {
    const auto weights = safetensors::load(test::fixture("nn/pmt_layout.safetensors"));
    const auto c = safetensors::load(test::fixture("nn/pmt_layout_case.safetensors"));
    fixture_window w = window_from_fixture(weights, c, extra_root);
    pmt_transition pmt(weights, w.sk);
    const std::size_t n = std::stoul(*c.metadata("transition"));
    REQUIRE(w.frames == pmt.context() + n + 1);
    const std::size_t J = w.sk.size();
    std::vector<quatd> out_rot(n * J);
    std::vector<vec3d> out_trans(n * J);
    pmt.generate(w.rot, w.trans, n, out_rot, out_trans);

    const auto x = c.values("input");
    REQUIRE(pmt.input().size() == x.size());
    double worst_x = 0;
    for (std::size_t i = 0; i < x.size(); ++i) worst_x = std::max(worst_x, double(std::abs(pmt.input()[i] - x[i])));
    CHECK(worst_x < 1e-4);

    const auto gq = c.values("generated_quats");
    const auto gh = c.values("generated_hips");
    const auto gc = c.values("generated_contacts");
    const std::size_t shift = extra_root ? 1 : 0, NJ = J - shift;
    double worst_angle = 0, worst_pos = 0, worst_contact = 0;
    for (std::size_t i = 0; i < n; ++i) {
        // Hips in world space: through the extra root when there is one.
        const quatd anc = extra_root ? out_rot[i * J] : quatd::Identity();
        const vec3d anc_pos = extra_root ? out_trans[i * J] : vec3d::Zero();
        for (std::size_t k = 0; k < NJ; ++k) {
            const float* v = &gq[(i * NJ + k) * 4];
            const quatd want(v[0], v[1], v[2], v[3]);
            const quatd got = k == 0 ? anc * out_rot[i * J + shift] : out_rot[i * J + shift + k];
            worst_angle = std::max(worst_angle, got.angularDistance(want));
        }
        const vec3d hips = anc_pos + anc * out_trans[i * J + shift];
        worst_pos = std::max(worst_pos, (hips - vec3d(gh[i * 3], gh[i * 3 + 1], gh[i * 3 + 2])).norm());
        for (std::size_t k = 0; k < 4; ++k) worst_contact = std::max(worst_contact, double(std::abs(pmt.contacts()[i * 4 + k] - gc[i * 4 + k])));
    }
    CHECK(worst_angle < 1e-3);   // radians: float network, float 6D
    CHECK(worst_pos < 1e-4);
    CHECK(worst_contact < 1e-4);
}

}  // namespace

TEST_CASE("PMT transition: the same input and frames as the training code (Bandai window)") {
    check_against_fixture(false);
}

TEST_CASE("PMT transition: a skeleton with a translating root above the Hips gives the same world motion") {
    check_against_fixture(true);
}

TEST_CASE("PMT transition: refuses what it cannot do, naming it") {
    const auto weights = safetensors::load(test::fixture("nn/pmt_layout.safetensors"));
    const auto c = safetensors::load(test::fixture("nn/pmt_layout_case.safetensors"));
    fixture_window w = window_from_fixture(weights, c, false);

    // Weights without a layout (the kernel fixture): the error names the metadata entry.
    CHECK_THROWS_WITH_AS(pmt_transition(safetensors::load(test::fixture("nn/pmt_tiny.safetensors")), w.sk),
                         doctest::Contains("state_layout: is missing"), s2m::error);

    // A skeleton without a joint the network needs.
    skeleton other = w.sk;
    other.names[4] = "Skull";
    CHECK_THROWS_WITH_AS(pmt_transition(weights, other), doctest::Contains("no joint 'Head'"), s2m::error);

    pmt_transition pmt(weights, w.sk);
    const std::size_t J = w.sk.size();
    std::vector<quatd> rot(71 * J);
    std::vector<vec3d> trans(71 * J);
    std::vector<quatd> wr((pmt.context() + 72) * J, quatd::Identity());
    std::vector<vec3d> wt((pmt.context() + 72) * J, vec3d::Zero());
    CHECK_THROWS_WITH_AS(pmt.generate(wr, wt, 71, rot, trans), doctest::Contains("1 to 70"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt.generate(wr, wt, 20, std::span(rot).first(20 * J), std::span(trans).first(20 * J)),
                         doctest::Contains("sizes"), s2m::error);
}

TEST_CASE("PMT state layout: malformed metadata names the field") {
    const auto weights = safetensors::load(test::fixture("nn/pmt_layout.safetensors"));
    const std::string good = *weights.metadata("state_layout");
    CHECK_NOTHROW(pmt_state_layout::parse(good, "w.safetensors"));
    auto broken = [&](auto edit) {
        auto j = nlohmann::json::parse(good);
        edit(j);
        return j.dump();
    };
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse("{", "w.safetensors"),
                         doctest::Contains("w.safetensors: /__metadata__/state_layout: is not JSON"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse(broken([](auto& j) { j.erase("mean"); }), "w.safetensors"),
                         doctest::Contains("/__metadata__/state_layout/mean: is missing"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse(broken([](auto& j) { j["std"][3] = 0; }), "w.safetensors"),
                         doctest::Contains("/__metadata__/state_layout/std/3: must be positive"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse(broken([](auto& j) { j["parents"][2] = 5; }), "w.safetensors"),
                         doctest::Contains("/__metadata__/state_layout/parents/2"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse(broken([](auto& j) { j["features"][1]["width"] = 4; }), "w.safetensors"),
                         doctest::Contains("/__metadata__/state_layout/features/1/width"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse(broken([](auto& j) { j["transition_frames"] = "5..70"; }), "w.safetensors"),
                         doctest::Contains("/__metadata__/state_layout/transition_frames: must be [min, max]"), s2m::error);
    CHECK_THROWS_WITH_AS(pmt_state_layout::parse(broken([](auto& j) { j["version"] = 2; }), "w.safetensors"),
                         doctest::Contains("/__metadata__/state_layout/version: must be 1"), s2m::error);
}

TEST_CASE("PMT transition: prepare, a network run elsewhere, finish gives what generate gives") {
    const auto weights = safetensors::load(test::fixture("nn/pmt_layout.safetensors"));
    const auto c = safetensors::load(test::fixture("nn/pmt_layout_case.safetensors"));
    fixture_window w = window_from_fixture(weights, c, true);
    pmt_transition pmt(weights, w.sk);
    const std::size_t n = std::stoul(*c.metadata("transition")), J = w.sk.size(), T = pmt.context() + n + 1;
    std::vector<quatd> rot(n * J), rot2(n * J);
    std::vector<vec3d> trans(n * J), trans2(n * J);
    pmt.generate(w.rot, w.trans, n, rot, trans);

    const auto x = pmt.prepare(w.rot, w.trans, n, rot2, trans2);
    const std::vector<float> input(x.begin(), x.end());
    std::vector<float> y(T * pmt.layout().state_width);
    nn::progressive_mask_transformer other(weights);   // "elsewhere": another instance of the network
    other.forward(input, T, y);
    CHECK_THROWS_WITH_AS(pmt.finish(std::span<const float>(y).first(y.size() - 1), n, rot2, trans2), doctest::Contains("finish()"),
                         s2m::error);
    pmt.finish(y, n, rot2, trans2);
    CHECK(rot2 == rot);
    CHECK(trans2 == trans);
    CHECK_THROWS_WITH_AS(pmt.finish(y, n, rot2, trans2), doctest::Contains("finish()"), s2m::error);   // once per prepare
}
