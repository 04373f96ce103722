// bench/nn_compare.sh's side of our kernels outside bench_nn: the Progressive Mask Transformer's
// forward pass (include/s2m/nn/progressive_mask_transformer.hpp) behind a few C functions, built
//   - by Emscripten (-O3 -msimd128 -fexceptions, as the project's wasm build) into pmt_bench.mjs +
//     .wasm, which run_node.mjs (node) and page.html (Chromium) load and time, and
//   - natively (-O3 -march=native, as bench_nn) into a program that writes the output of one window
//     for the comparison with onnxruntime, and times single runs as a cross-check of bench_nn:
//       pmt_bench WEIGHTS INPUTS PASSES OUT.f32 [WARMUP RUNS]
//     INPUTS is the safetensors file of tools/train/model.py --inputs (tensor x [1, T, S+1]); OUT.f32
//     gets the T x S output floats (little-endian); stdout one JSON object with the median time, each
//     run's (ms) and the max abs difference from torch's output y_rP, when INPUTS has it.
//
// The C interface (every function returns -1 / a negative value on error; pmt_error() says why):
//   int    pmt_load(const unsigned char* bytes, size_t size)   a network from a safetensors file's bytes
//   int    pmt_input_width(int net), pmt_output_width(int net), pmt_max_tokens(int net)
//   double pmt_multiply_adds(int net, size_t tokens)            one pass's multiply-adds
//   int    pmt_forward(int net, const float* x, size_t tokens, float* out, size_t passes)
//   const char* pmt_error(void)
#include <s2m/nn/progressive_mask_transformer.hpp>
#include <s2m/nn/safetensors.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <span>
#include <string>
#include <vector>

#ifdef __EMSCRIPTEN__
#include <emscripten/emscripten.h>
#define PMT_EXPORT extern "C" EMSCRIPTEN_KEEPALIVE
#else
#define PMT_EXPORT extern "C"
#endif

namespace {

std::vector<std::unique_ptr<s2m::nn::progressive_mask_transformer>> nets;
std::string last_error;

s2m::nn::progressive_mask_transformer* net_at(int net) {
    if (net < 0 || std::size_t(net) >= nets.size()) {
        last_error = "no network " + std::to_string(net);
        return nullptr;
    }
    return nets[std::size_t(net)].get();
}

}  // namespace

PMT_EXPORT const char* pmt_error(void) { return last_error.c_str(); }

PMT_EXPORT int pmt_load(const unsigned char* bytes, std::size_t size) {
    try {
        const auto w = s2m::nn::safetensors::parse(std::as_bytes(std::span<const unsigned char>(bytes, size)), "weights");
        nets.push_back(std::make_unique<s2m::nn::progressive_mask_transformer>(w));
        return int(nets.size() - 1);
    } catch (const std::exception& e) {
        last_error = e.what();
        return -1;
    }
}

PMT_EXPORT int pmt_input_width(int net) {
    const auto* n = net_at(net);
    return n ? int(n->input_width()) : -1;
}
PMT_EXPORT int pmt_output_width(int net) {
    const auto* n = net_at(net);
    return n ? int(n->output_width()) : -1;
}
PMT_EXPORT int pmt_max_tokens(int net) {
    const auto* n = net_at(net);
    return n ? int(n->max_tokens()) : -1;
}
PMT_EXPORT double pmt_multiply_adds(int net, std::size_t tokens) {
    const auto* n = net_at(net);
    return n ? n->multiply_adds(tokens) : -1.0;
}

PMT_EXPORT int pmt_forward(int net, const float* x, std::size_t tokens, float* out, std::size_t passes) {
    auto* n = net_at(net);
    if (!n) return -1;
    try {
        n->forward({x, tokens * n->input_width()}, tokens, {out, tokens * n->output_width()}, passes);
        return 0;
    } catch (const std::exception& e) {
        last_error = e.what();
        return -1;
    }
}

#ifndef __EMSCRIPTEN__
int main(int argc, char** argv) {
    if (argc != 5 && argc != 7) {
        std::fprintf(stderr, "usage: %s WEIGHTS INPUTS PASSES OUT.f32 [WARMUP RUNS]\n", argv[0]);
        return 2;
    }
    try {
        const auto weights = s2m::nn::safetensors::load(argv[1]);
        s2m::nn::progressive_mask_transformer net(weights);
        const auto inputs = s2m::nn::safetensors::load(argv[2]);
        const auto& shape = inputs.shape("x");
        if (shape.size() != 3 || shape[0] != 1 || shape[2] != net.input_width())
            throw s2m::error(argv[2], "x is " + s2m::nn::safetensors::shape_text(shape) + ", the network takes [1, T, " +
                                          std::to_string(net.input_width()) + "]");
        const std::size_t tokens = shape[1];
        const auto x = inputs.values("x");
        const std::size_t passes = std::size_t(std::atoi(argv[3]));
        const int warmup = argc == 7 ? std::atoi(argv[5]) : 0, runs = argc == 7 ? std::atoi(argv[6]) : 1;
        std::vector<float> out(tokens * net.output_width());
        for (int i = 0; i < warmup; ++i) net.forward(x, tokens, out, passes);
        std::vector<double> ms;
        for (int i = 0; i < runs; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            net.forward(x, tokens, out, passes);
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::FILE* f = std::fopen(argv[4], "wb");
        if (!f || std::fwrite(out.data(), sizeof(float), out.size(), f) != out.size() || std::fclose(f) != 0)
            throw s2m::error(argv[4], "cannot write");
        // torch's output of the same window, when model.py wrote it (y_rP).
        double diff = -1.0;
        const std::string torch_y = "y_r" + std::to_string(passes);
        if (inputs.contains(torch_y)) {
            const auto y = inputs.values(torch_y);
            if (y.size() != out.size()) throw s2m::error(argv[2], torch_y + " has " + std::to_string(y.size()) + " floats");
            diff = 0.0;
            for (std::size_t i = 0; i < y.size(); ++i) {
                const double d = std::abs(double(y[i]) - double(out[i]));
                if (!(d <= diff)) diff = d;  // NaN propagates
            }
        }
        std::string times = "[";
        for (std::size_t i = 0; i < ms.size(); ++i) times += (i ? ", " : "") + std::to_string(ms[i]);
        times += "]";
        std::sort(ms.begin(), ms.end());
        const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
        std::printf("{\"ms\": %.6f, \"warmup\": %d, \"runs\": %d, \"multiply_adds\": %.0f", median, warmup, runs,
                    net.multiply_adds(tokens));
        if (diff >= 0.0) std::printf(", \"diff_vs_torch\": %.9g", diff);
        std::printf(", \"times\": %s}\n", times.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "pmt_bench: %s\n", e.what());
        return 1;
    }
}
#endif
