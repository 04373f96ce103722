// The nn kernels against plain reference loops: gemm (every epilogue, sizes that do not fill a
// panel or a row block), layer norm, the activations, vexp, and attention with a mask and relative
// keys, the latter by the definition in attention.hpp.
#include <s2m/nn/activations.hpp>
#include <s2m/nn/attention.hpp>
#include <s2m/nn/gemm.hpp>
#include <s2m/nn/layer_norm.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

std::vector<float> random_vector(std::size_t n, std::mt19937& rng, float scale = 1.0f) {
    std::normal_distribution<float> d(0.0f, scale);
    std::vector<float> v(n);
    for (float& x : v) x = d(rng);
    return v;
}

float max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
    float m = 0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

}  // namespace

TEST_CASE("gemm equals the plain triple loop for every epilogue and awkward sizes") {
    std::mt19937 rng(1);
    for (const auto [m, k, n] : {std::array<std::size_t, 3>{1, 1, 1}, {5, 7, 3}, {6, 16, 32}, {13, 33, 47},
                                 {81, 256, 768}, {81, 139, 128}, {7, 2, 512}}) {
        const auto a = random_vector(m * k, rng), w = random_vector(n * k, rng), b = random_vector(n, rng);
        const s2m::nn::packed_matrix pw(w, n, k, b);
        std::vector<float> ref(m * n);
        for (std::size_t i = 0; i < m; ++i)
            for (std::size_t j = 0; j < n; ++j) {
                double s = b[j];
                for (std::size_t kk = 0; kk < k; ++kk) s += double(a[i * k + kk]) * double(w[j * k + kk]);
                ref[i * n + j] = float(s);
            }
        const float tol = 1e-5f * float(k);
        std::vector<float> c(m * n, 0.0f);
        s2m::nn::gemm(a.data(), m, k, pw, c.data(), n);
        CHECK(max_abs_diff(c, ref) <= tol);
        s2m::nn::gemm(a.data(), m, k, pw, c.data(), n, s2m::nn::epilogue::relu);
        std::vector<float> rr = ref;
        for (float& x : rr) x = std::max(x, 0.0f);
        CHECK(max_abs_diff(c, rr) <= tol);
        std::vector<float> acc(m * n, 1.5f), ra = ref;
        for (float& x : ra) x += 1.5f;
        s2m::nn::gemm(a.data(), m, k, pw, acc.data(), n, s2m::nn::epilogue::accumulate);
        CHECK(max_abs_diff(acc, ra) <= tol);
    }
}

TEST_CASE("gemm writes only its own columns of a wider output") {
    std::mt19937 rng(2);
    const std::size_t m = 9, k = 5, n = 3, ldc = 11;
    const auto a = random_vector(m * k, rng), w = random_vector(n * k, rng);
    const s2m::nn::packed_matrix pw(w, n, k);
    std::vector<float> c(m * ldc, 42.0f);
    s2m::nn::gemm(a.data(), m, k, pw, c.data(), ldc);
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = n; j < ldc; ++j) CHECK(c[i * ldc + j] == 42.0f);
}

TEST_CASE("layer norm, GELU, ReLU and PReLU match their definitions") {
    std::mt19937 rng(3);
    const std::size_t rows = 4, width = 37;
    const auto x = random_vector(rows * width, rng, 3.0f), g = random_vector(width, rng), b = random_vector(width, rng);
    std::vector<float> y(rows * width);
    s2m::nn::layer_norm(x.data(), rows, width, width, g, b, y.data(), width);
    for (std::size_t r = 0; r < rows; ++r) {
        double mean = 0, var = 0;
        for (std::size_t c = 0; c < width; ++c) mean += x[r * width + c];
        mean /= double(width);
        for (std::size_t c = 0; c < width; ++c) var += (x[r * width + c] - mean) * (x[r * width + c] - mean);
        var /= double(width);
        for (std::size_t c = 0; c < width; ++c)
            CHECK(y[r * width + c] == doctest::Approx((x[r * width + c] - mean) / std::sqrt(var + 1e-5) * g[c] + b[c]).epsilon(1e-5));
    }
    std::vector<float> v{-3.0f, -0.5f, 0.0f, 0.5f, 3.0f};
    auto gl = v;
    s2m::nn::gelu(gl);
    CHECK(gl[0] == doctest::Approx(-0.00404969f).epsilon(1e-4));  // torch.nn.functional.gelu(-3)
    CHECK(gl[3] == doctest::Approx(0.34573123f).epsilon(1e-5));
    auto rl = v;
    s2m::nn::relu(rl);
    CHECK(rl == std::vector<float>{0, 0, 0, 0.5f, 3.0f});
    auto pr = v;
    const float slope = 0.25f;
    s2m::nn::prelu(pr.data(), 1, 5, 5, std::span<const float>(&slope, 1));
    CHECK(pr == std::vector<float>{-0.75f, -0.125f, 0, 0.5f, 3.0f});
}

TEST_CASE("vexp is within 3e-7 relative of exp and exactly 0 far below") {
    using namespace s2m::nn::detail;
    float worst = 0;
    for (float x = -87.0f; x < 88.0f; x += 0.0137f) {
        float in[lanes], out[lanes];
        for (std::size_t i = 0; i < lanes; ++i) in[i] = x + float(i) * 1e-3f;
        storeu(out, vexp(loadu(in)));
        for (std::size_t i = 0; i < lanes; ++i) worst = std::max(worst, std::abs(out[i] / std::exp(in[i]) - 1.0f));
    }
    CHECK(worst < 3e-7f);
    float in[lanes], out[lanes];
    for (std::size_t i = 0; i < lanes; ++i) in[i] = -1e9f;
    storeu(out, vexp(loadu(in)));
    for (std::size_t i = 0; i < lanes; ++i) CHECK(out[i] == 0.0f);
}

TEST_CASE("attention with a mask and relative keys equals its definition") {
    std::mt19937 rng(4);
    for (const auto& shape : {std::array<std::size_t, 4>{1, 8, 1, 1}, {5, 12, 3, 7}, {24, 32, 4, 24},
                              {81, 256, 8, 81}, {17, 40, 2, 30}}) {
        const std::size_t t = shape[0], d = shape[1], heads = shape[2], tmax = shape[3];  // no bindings: INFO captures
        const std::size_t dh = d / heads;
        const auto qkv = random_vector(t * 3 * d, rng), table = random_vector((2 * tmax - 1) * dh, rng);
        std::vector<float> mask(t * t, 0.0f);
        for (std::size_t j = 0; j < t; ++j)
            if (j % 3 == 1) for (std::size_t i = 0; i < t; ++i) mask[i * t + j] = -1e9f;
        for (std::size_t i = 0; i < t; ++i) mask[i * t + i] += 0.3f;  // a non-uniform part too
        const s2m::nn::relative_keys rel(table, tmax, dh);
        for (bool use_mask : {false, true})
            for (bool use_rel : {false, true}) {
                std::vector<float> scratch(s2m::nn::attention_scratch(t, dh)), ctx(t * d);
                s2m::nn::attention(qkv.data(), t, d, heads, 3 * d, use_mask ? mask.data() : nullptr, t,
                                   use_rel ? &rel : nullptr, ctx.data(), d, scratch);
                std::vector<float> ref(t * d);
                for (std::size_t h = 0; h < heads; ++h)
                    for (std::size_t i = 0; i < t; ++i) {
                        std::vector<double> l(t);
                        double mx = -1e300;
                        for (std::size_t j = 0; j < t; ++j) {
                            double s = 0;
                            for (std::size_t c = 0; c < dh; ++c) {
                                const double q = qkv[i * 3 * d + h * dh + c];
                                s += q * qkv[j * 3 * d + d + h * dh + c];
                                if (use_rel) s += q * table[(j + tmax - 1 - i) * dh + c];
                            }
                            l[j] = s / std::sqrt(double(dh)) + (use_mask ? mask[i * t + j] : 0.0);
                            mx = std::max(mx, l[j]);
                        }
                        double z = 0;
                        for (double& v : l) z += (v = std::exp(v - mx));
                        for (std::size_t c = 0; c < dh; ++c) {
                            double s = 0;
                            for (std::size_t j = 0; j < t; ++j) s += l[j] / z * qkv[j * 3 * d + 2 * d + h * dh + c];
                            ref[i * d + h * dh + c] = float(s);
                        }
                    }
                INFO("T " << t << " d " << d << " mask " << use_mask << " rel " << use_rel);
                CHECK(max_abs_diff(ctx, ref) < 2e-5f);
            }
    }
}
