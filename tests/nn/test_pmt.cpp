// The Progressive Mask Transformer's forward pass against PyTorch (tools/train/model.py): the
// committed fixture (tools/train/make_parity_fixture.py) holds a small random-weight network and
// windows with PyTorch's outputs, under every mask schedule, 1 to 3 passes, short windows and
// scattered frames to generate. Within 1e-4 (max abs), natively and in WebAssembly.
#include <s2m/nn/progressive_mask_transformer.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using s2m::nn::mask_schedule;
using s2m::nn::progressive_mask_transformer;
using s2m::nn::safetensors;

TEST_CASE("PMT: the architecture is read from the weights file") {
    const progressive_mask_transformer net(safetensors::load(s2m::test::fixture("nn/pmt_tiny.safetensors")));
    CHECK(net.model() == 32);
    CHECK(net.heads() == 4);
    CHECK(net.layers() == 2);
    CHECK(net.ffn() == 48);
    CHECK(net.max_tokens() == 24);
    CHECK(net.iterations() == 3);
    CHECK(net.input_width() == 14);
    CHECK(net.output_width() == 13);
    CHECK(net.schedule() == mask_schedule::iteration);
}

TEST_CASE("PMT: outputs equal PyTorch's within 1e-4 for every case of the fixture") {
    progressive_mask_transformer net(safetensors::load(s2m::test::fixture("nn/pmt_tiny.safetensors")));
    const auto cases = safetensors::load(s2m::test::fixture("nn/pmt_tiny_cases.safetensors"));
    REQUIRE(cases.metadata().size() == 8);
    for (const auto& entry : cases.metadata()) {
        const std::string& name = entry.first;  // no bindings: INFO captures
        const std::string& what = entry.second;
        std::istringstream in(what);
        std::string schedule;
        std::size_t passes = 0;
        in >> schedule >> passes;
        net.set_schedule(schedule == "iteration" ? mask_schedule::iteration
                         : schedule == "layer"   ? mask_schedule::layer
                                                 : mask_schedule::none);
        const auto x = cases.values(name + ".x");
        const auto y = cases.values(name + ".y");
        const std::size_t tokens = cases.shape(name + ".x").at(0);
        std::vector<float> out(tokens * net.output_width(), 0.0f);
        net.forward(x, tokens, out, passes);
        float worst = 0;
        for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, std::abs(out[i] - y[i]));
        INFO(name);
        CHECK(worst <= 1e-4f);
        // Known frames are copied exactly.
        for (std::size_t t = 0; t < tokens; ++t)
            if (x[t * net.input_width() + net.output_width()] < 0.5f)
                for (std::size_t c = 0; c < net.output_width(); ++c)
                    CHECK(out[t * net.output_width() + c] == x[t * net.input_width() + c]);
    }
}

TEST_CASE("PMT: the dynamic mask reveals the frames next to the keyframes first") {
    std::vector<unsigned char> gen{0, 0, 1, 1, 1, 1, 1, 1, 1, 0}, hidden(10);
    s2m::nn::central_hidden(gen, 0, 3, hidden);  // the first pass hides all 7
    CHECK(hidden == std::vector<unsigned char>{0, 0, 1, 1, 1, 1, 1, 1, 1, 0});
    s2m::nn::central_hidden(gen, 1, 3, hidden);  // 7 - floor(7/3) = 5, centred
    CHECK(hidden == std::vector<unsigned char>{0, 0, 0, 1, 1, 1, 1, 1, 0, 0});
    s2m::nn::central_hidden(gen, 2, 3, hidden);  // 7 - floor(14/3) = 3
    CHECK(hidden == std::vector<unsigned char>{0, 0, 0, 0, 1, 1, 1, 0, 0, 0});
    std::vector<float> kd(20);
    s2m::nn::keyframe_distances(gen, kd);
    CHECK(kd[2 * 2] == 1.0f);
    CHECK(kd[2 * 2 + 1] == 7.0f);
    CHECK(kd[2 * 8] == 7.0f);
    CHECK(kd[2 * 8 + 1] == 1.0f);
    CHECK(kd[0] == 0.0f);
    CHECK(kd[1] == 0.0f);
}

TEST_CASE("PMT: bad windows and bad weights are errors") {
    progressive_mask_transformer net(safetensors::load(s2m::test::fixture("nn/pmt_tiny.safetensors")));
    std::vector<float> x(25 * 14), out(25 * 13);
    CHECK_THROWS_WITH(net.forward(x, 25, out), "a window of 25 frames; this network takes 1 to 24");
    CHECK_THROWS_WITH(net.forward(x, 24, out, 4), "4 passes; this network has step embeddings for 3");
    CHECK_THROWS_WITH(net.forward(std::span<const float>(x).first(10), 24, out), doctest::Contains("the window needs 336 input"));

    // A weights file without a tensor the network needs, or with a wrong shape.
    const auto full = safetensors::load(s2m::test::fixture("nn/pmt_tiny.safetensors"));
    std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<float>>> t;
    for (const auto& n : full.names()) {
        const auto v = full.values(n);
        t[n] = {full.shape(n), {v.begin(), v.end()}};
    }
    auto load = [](const std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<float>>>& m,
                   std::map<std::string, std::string> meta = {}) {
        const std::string bytes = s2m::nn::write_safetensors(m, meta);
        progressive_mask_transformer p(
            safetensors::parse(std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), "bad.safetensors"));
    };
    CHECK_NOTHROW(load(t));
    auto missing = t;
    missing.erase("layers.1.ffn.2.bias");
    CHECK_THROWS_WITH(load(missing), "bad.safetensors: /layers.1.ffn.2.bias: tensor is missing");
    auto wrong = t;
    wrong["layers.0.attn.out.weight"].first = {16, 64};
    CHECK_THROWS_WITH(load(wrong), "bad.safetensors: /layers.0.attn.out.weight/shape: is [16, 64], the network expects [32, 32]");
    CHECK_THROWS_WITH(load(t, {{"mask_schedule", "sometimes"}}),
                      "bad.safetensors: /__metadata__/mask_schedule: 'sometimes' is not iteration, layer or none");
    auto no_layers = t;
    for (const auto& n : full.names())
        if (n.rfind("layers.", 0) == 0) no_layers.erase(n);
    CHECK_THROWS_WITH(load(no_layers), "bad.safetensors: /layers.0.norm1.weight: tensor is missing (no layer)");
}
