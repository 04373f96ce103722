// Fuzzes the weights file (safetensors) and the network loader: any bytes either load or throw
// s2m::error; a network that loads runs a window and gives finite output for finite input... or at
// least never crashes (random weights may overflow to inf, which is allowed).
#include <s2m/nn/progressive_mask_transformer.hpp>
#include <s2m/nn/safetensors.hpp>

#include <cstdint>
#include <optional>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::optional<s2m::nn::safetensors> w;
    try {
        w = s2m::nn::safetensors::parse(std::as_bytes(std::span<const std::uint8_t>(data, size)), "fuzz.safetensors");
    } catch (const s2m::error&) {
        return 0;
    }
    for (const auto& name : w->names()) (void)w->values(name);
    try {
        s2m::nn::progressive_mask_transformer net(*w);
        const std::size_t t = net.max_tokens() < 12 ? net.max_tokens() : 12;
        std::vector<float> x(t * net.input_width(), 0.5f), out(t * net.output_width());
        for (std::size_t i = 1; i + 1 < t; ++i) x[i * net.input_width() + net.output_width()] = 1.0f;
        net.forward(x, t, out);
    } catch (const s2m::error&) {
    }
    return 0;
}
