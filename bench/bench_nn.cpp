// The transformer kernels: one Progressive Mask Transformer window (T = 81: 10 context frames, 70 to
// generate, 1 target), batch 1, one thread, for the two sizes of the kernels issue and 1 or 3 passes;
// and the matrix product alone against Eigen's (the peer in this binary; bench/nn_compare.sh sets the
// whole pass against onnxruntime). The weights are random: tools/train/model.py --random writes them
// (bench/nn_compare.sh does), into $S2M_NN_DIR (default build/nn).
#include <s2m/nn/gemm.hpp>
#include <s2m/nn/progressive_mask_transformer.hpp>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace {

std::filesystem::path model_dir() {
    const char* d = std::getenv("S2M_NN_DIR");
    return d ? d : std::filesystem::path(S2M_SOURCE_DIR) / "build" / "nn";
}

/// The window of the benchmark: context frames 0-9 and frame 80 known, 10-79 to generate.
std::vector<float> bench_window(const s2m::nn::progressive_mask_transformer& net, std::size_t tokens) {
    std::mt19937 rng(3);
    std::normal_distribution<float> n(0.0f, 1.0f);
    std::vector<float> x(tokens * net.input_width());
    for (std::size_t t = 0; t < tokens; ++t) {
        for (std::size_t c = 0; c < net.output_width(); ++c) x[t * net.input_width() + c] = n(rng);
        x[t * net.input_width() + net.output_width()] = (t >= 10 && t + 1 < tokens) ? 1.0f : 0.0f;
    }
    return x;
}

void bm_pmt(benchmark::State& state, const std::string& model, std::size_t passes) {
    const auto path = model_dir() / (model + ".safetensors");
    if (!std::filesystem::exists(path)) {
        state.SkipWithError(("no " + path.string() + ": run bench/nn_compare.sh, or tools/train/model.py --random").c_str());
        return;
    }
    s2m::nn::progressive_mask_transformer net(s2m::nn::safetensors::load(path));
    const std::size_t tokens = 81;
    const auto x = bench_window(net, tokens);
    std::vector<float> out(tokens * net.output_width());
    for (auto _ : state) {
        net.forward(x, tokens, out, passes);
        benchmark::DoNotOptimize(out.data());
    }
    state.counters["GFLOP/s"] = benchmark::Counter(2.0 * net.multiply_adds(tokens) * double(passes) * 1e-9,
                                                   benchmark::Counter::kIsIterationInvariantRate);
}

constexpr int gemm_m = 81, gemm_k = 256, gemm_n = 768;  // a d256 layer's fused q/k/v projection

void bm_gemm_ours(benchmark::State& state) {
    std::mt19937 rng(1);
    std::normal_distribution<float> n(0.0f, 1.0f);
    std::vector<float> a(gemm_m * gemm_k), w(gemm_n * gemm_k), b(gemm_n), c(gemm_m * gemm_n);
    for (auto* v : {&a, &w, &b})
        for (float& e : *v) e = n(rng);
    const s2m::nn::packed_matrix pw(w, gemm_n, gemm_k, b);
    for (auto _ : state) {
        s2m::nn::gemm(a.data(), gemm_m, gemm_k, pw, c.data(), gemm_n);
        benchmark::DoNotOptimize(c.data());
    }
    state.counters["GFLOP/s"] = benchmark::Counter(2.0 * gemm_m * gemm_k * gemm_n * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void bm_gemm_eigen(benchmark::State& state) {
    using mat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const mat a = mat::Random(gemm_m, gemm_k), w = mat::Random(gemm_n, gemm_k);
    const Eigen::RowVectorXf b = Eigen::RowVectorXf::Random(gemm_n);
    mat c(gemm_m, gemm_n);
    for (auto _ : state) {
        c.noalias() = a * w.transpose();
        c.rowwise() += b;
        benchmark::DoNotOptimize(c.data());
    }
    state.counters["GFLOP/s"] = benchmark::Counter(2.0 * gemm_m * gemm_k * gemm_n * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

}  // namespace

BENCHMARK(bm_gemm_ours)->Name("gemm/81x256x768/ours")->Unit(benchmark::kMicrosecond);
BENCHMARK(bm_gemm_eigen)->Name("gemm/81x256x768/eigen")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(bm_pmt, d256_l6_r1, "d256_l6", 1)->Name("pmt/d256_l6/r1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pmt, d256_l6_r3, "d256_l6", 3)->Name("pmt/d256_l6/r3")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pmt, d128_l4_r1, "d128_l4", 1)->Name("pmt/d128_l4/r1")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_pmt, d128_l4_r3, "d128_l4", 3)->Name("pmt/d128_l4/r3")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
