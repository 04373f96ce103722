// The learned feature's encoder: its input window, the network and its file's errors (parity with
// PyTorch on a real take: test_pose_window_encoder_realdata.cpp).
#include <s2m/core/euler.hpp>
#include <s2m/features/pose_window_encoder.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <random>

using namespace s2m;

namespace {
using tensors = std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<float>>>;

// Two joints, offsets {-1, 0}: 12 inputs -> 3 hidden (ReLU) -> 2 code values, small random weights.
tensors tiny_tensors(unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-0.5f, 0.5f);
    auto random = [&](std::size_t n) {
        std::vector<float> v(n);
        for (auto& x : v) x = u(rng);
        return v;
    };
    tensors t;
    t["input_mean"] = {{12}, random(12)};
    std::vector<float> sd = random(12);
    for (auto& x : sd) x = 0.6f + x;
    t["input_std"] = {{12}, sd};
    t["encoder.0.weight"] = {{3, 12}, random(36)};
    t["encoder.0.bias"] = {{3}, random(3)};
    t["encoder.2.weight"] = {{2, 3}, random(6)};
    t["encoder.2.bias"] = {{2}, random(2)};
    return t;
}
std::map<std::string, std::string> tiny_metadata() {
    return {{"format", "s2m-pose-window-encoder-1"}, {"offsets", "[-1, 0]"}, {"joints", "[\"Hips\", \"Head\"]"}};
}
std::string tiny_file(const tensors& t = tiny_tensors(), const std::map<std::string, std::string>& m = tiny_metadata()) {
    return nn::write_safetensors(t, m);
}

skeleton small_skeleton() {
    skeleton s;
    const int hips = int(s.add_joint("Hips", -1, vec3d(0, 0.9, 0)));
    s.add_joint("Head", hips, vec3d(0, 0.6, 0));
    s.add_joint("Hand_L", hips, vec3d(0.4, 0.1, 0));
    return s;
}

// Three frames: walking along +x while facing +x (yaw 90 degrees), the head nodding.
clip_kinematics small_kinematics(const skeleton& s) {
    clip c;
    c.frame_time = 1.0 / 30;
    c.resize(3, s.size());
    for (std::size_t f = 0; f < 3; ++f) {
        auto t = c.translations_at(f);
        auto r = c.rotations_at(f);
        for (std::size_t j = 0; j < s.size(); ++j) t[j] = s.offsets[j];
        t[0] = vec3d(0.05 * double(f), 0.9, 0.0);
        r[0] = axis_rotation(axis::y, std::acos(-1.0) / 2);
        r[1] = axis_rotation(axis::x, 0.2 * double(f));
    }
    clip_kinematics k;
    k.compute(s, c, character_root{0, vec3d::UnitZ()});
    return k;
}

std::string error_of(const std::string& bytes) {
    try {
        (void)pose_window_encoder::parse(bytes, "enc.safetensors");
    } catch (const s2m::error& e) {
        return e.what();
    }
    return "no error";
}
}  // namespace

TEST_CASE("pose window encoder: the input is each offset frame's joints in the current character frame") {
    const auto enc = pose_window_encoder::parse(tiny_file(), "enc.safetensors");
    CHECK(enc.input_size() == 12);
    CHECK(enc.code_size() == 2);
    const skeleton s = small_skeleton();
    const auto joints = enc.bind(s);
    REQUIRE(joints == std::vector<std::size_t>{0, 1});
    const clip_kinematics k = small_kinematics(s);
    std::vector<float> in(12);
    enc.input_of(k, joints, 1, in);
    // Frame 1's character frame: origin (0.05, 0, 0), facing +x. Offset -1 is frame 0: the Hips 5 cm
    // behind, 0.9 m up; offset 0 is frame 1: the Hips at the origin.
    CHECK(in[0] == doctest::Approx(0.0).epsilon(1e-6));
    CHECK(in[1] == doctest::Approx(0.9));
    CHECK(in[2] == doctest::Approx(-0.05));
    CHECK(in[6] == doctest::Approx(0.0).epsilon(1e-6));
    CHECK(in[8] == doctest::Approx(0.0).epsilon(1e-6));
    // The Head joint sits 0.6 m above the Hips (its own nod moves only joints below it).
    CHECK(in[10] == doctest::Approx(0.9 + 0.6));
    // Frame 0 clamps offset -1 to itself.
    enc.input_of(k, joints, 0, in);
    for (int i = 0; i < 6; ++i) CHECK(in[std::size_t(i)] == doctest::Approx(in[std::size_t(i) + 6]));
}

TEST_CASE("pose window encoder: codes are the network computed by hand, for every frame") {
    const tensors t = tiny_tensors();
    const auto enc = pose_window_encoder::parse(tiny_file(t), "enc.safetensors");
    const skeleton s = small_skeleton();
    const auto joints = enc.bind(s);
    const clip_kinematics k = small_kinematics(s);
    std::vector<float> codes(3 * 2);
    pose_window_encoder::scratch scratch;
    enc.encode(k, joints, codes, scratch);
    for (std::size_t f = 0; f < 3; ++f) {
        std::vector<float> in(12);
        enc.input_of(k, joints, f, in);
        for (std::size_t i = 0; i < 12; ++i) in[i] = (in[i] - t.at("input_mean").second[i]) / t.at("input_std").second[i];
        float hidden[3];
        for (std::size_t h = 0; h < 3; ++h) {
            float v = t.at("encoder.0.bias").second[h];
            for (std::size_t i = 0; i < 12; ++i) v += t.at("encoder.0.weight").second[h * 12 + i] * in[i];
            hidden[h] = std::max(v, 0.0f);
        }
        for (std::size_t c = 0; c < 2; ++c) {
            float v = t.at("encoder.2.bias").second[c];
            for (std::size_t h = 0; h < 3; ++h) v += t.at("encoder.2.weight").second[c * 3 + h] * hidden[h];
            CHECK(codes[f * 2 + c] == doctest::Approx(v).epsilon(1e-5));
        }
    }
}

TEST_CASE("pose window encoder: a skeleton without one of its joints is an error naming the joint") {
    const auto enc = pose_window_encoder::parse(tiny_file(), "enc.safetensors");
    skeleton s;
    s.add_joint("Hips", -1, vec3d(0, 0.9, 0));
    try {
        (void)enc.bind(s);
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(std::string(e.what()) == "enc.safetensors: the encoder reads joint 'Head', which the skeleton does not have");
    }
}

TEST_CASE("pose window encoder: bad files are errors naming the field") {
    auto meta = tiny_metadata();
    meta.erase("format");
    CHECK(error_of(tiny_file(tiny_tensors(), meta)).find("enc.safetensors: /__metadata__/format: missing") == 0);
    meta = tiny_metadata();
    meta["format"] = "s2m-pmt-1";
    CHECK(error_of(tiny_file(tiny_tensors(), meta)).find("enc.safetensors: /__metadata__/format: 's2m-pmt-1' is not") == 0);
    meta = tiny_metadata();
    meta["offsets"] = "[-1, 0.5]";
    CHECK(error_of(tiny_file(tiny_tensors(), meta)) ==
          "enc.safetensors: /__metadata__/offsets: must be an array of integers within +-1000 (frames)");
    meta["offsets"] = "[18446744073709551615]";  // -1 if it wrapped to int64
    CHECK(error_of(tiny_file(tiny_tensors(), meta)) ==
          "enc.safetensors: /__metadata__/offsets: must be an array of integers within +-1000 (frames)");
    meta["offsets"] = "[99999999999]";
    CHECK(error_of(tiny_file(tiny_tensors(), meta)) ==
          "enc.safetensors: /__metadata__/offsets: must be an array of integers within +-1000 (frames)");
    meta["offsets"] = "{";
    CHECK(error_of(tiny_file(tiny_tensors(), meta)) == "enc.safetensors: /__metadata__/offsets: must be a JSON array");
    meta = tiny_metadata();
    meta["joints"] = "[]";
    CHECK(error_of(tiny_file(tiny_tensors(), meta)) == "enc.safetensors: /__metadata__/joints: must not be empty");

    auto t = tiny_tensors();
    t["input_std"].second[3] = 0;
    CHECK(error_of(tiny_file(t)) == "enc.safetensors: /input_std: every value must be positive");
    t = tiny_tensors();
    t["encoder.2.weight"] = {{2, 4}, std::vector<float>(8)};
    CHECK(error_of(tiny_file(t)) == "enc.safetensors: /encoder.2.weight/shape: must be [outputs, 3]");
    t = tiny_tensors();
    t.erase("encoder.0.weight");
    CHECK(error_of(tiny_file(t)).find("enc.safetensors: /encoder.0.weight: missing") == 0);
    t = tiny_tensors();
    t.erase("encoder.2.bias");
    CHECK(error_of(tiny_file(t)) == "enc.safetensors: /encoder.2.bias: missing");
    t = tiny_tensors();
    t["input_mean"] = {{11}, std::vector<float>(11)};
    CHECK(error_of(tiny_file(t)).find("enc.safetensors: /input_mean/shape:") == 0);
    CHECK(error_of("short").find("enc.safetensors@0: truncated") == 0);
}
