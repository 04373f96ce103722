// The committed learned encoder (data/learned_encoder.safetensors) against the PyTorch encoder that
// tools/train/learned_feature.py trained: inputs and codes of a Bandai validation take.
#include <s2m/features/joint_roles.hpp>
#include <s2m/features/pose_window_encoder.hpp>
#include <s2m/io/bvh.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <fstream>

using namespace s2m;

TEST_CASE("pose window encoder: the committed encoder reproduces PyTorch's codes on a Bandai validation take") {
    std::ifstream in(test::fixture("nn/learned_encoder_fixture.json"));
    REQUIRE(in);
    const auto fx = nlohmann::json::parse(in);
    const std::string take = fx["take"].get<std::string>();
    const int ds = take.rfind("dataset-1_", 0) == 0 ? 1 : 2;
    const auto dir = test::bandai_data_dir(ds);
    if (dir.empty()) {
        MESSAGE("Bandai ds" << ds << " not unpacked; skipped");
        return;
    }
    const auto doc = bvh::read_file(dir / take);
    const auto enc = pose_window_encoder::load(test::repo_data("learned_encoder.safetensors"));
    clip_kinematics k;
    k.compute(doc.skel, doc.motion, character_root{find_joint(doc.skel, joint_role::hips).value(), vec3d::UnitZ()});
    const auto joints = enc.bind(doc.skel);
    std::vector<float> codes(k.frame_count * enc.code_size());
    pose_window_encoder::scratch scratch;
    enc.encode(k, joints, codes, scratch);
    const auto frames = fx["frames"].get<std::vector<std::size_t>>();
    // The packed training data quantises rotations (about 1e-4 rad); inputs agree to about 0.5 mm.
    std::vector<float> input(enc.input_size());
    for (std::size_t i = 0; i < fx["inputs"].size(); ++i) {
        enc.input_of(k, joints, frames[i], input);
        double input_gap = 0;
        for (std::size_t v = 0; v < input.size(); ++v)
            input_gap = std::max(input_gap, std::abs(double(input[v]) - fx["inputs"][i][v].get<double>()));
        CHECK(input_gap < 2e-3);
    }
    double worst = 0;
    for (std::size_t i = 0; i < frames.size(); ++i)
        for (std::size_t c = 0; c < enc.code_size(); ++c)
            worst = std::max(worst, std::abs(double(codes[frames[i] * enc.code_size() + c]) - fx["codes"][i][c].get<double>()));
    MESSAGE("largest code difference " << worst);
    CHECK(worst < 0.02);
}
