// s2m::nn::packed_matrix and gemm: C = A * W^T + bias, the product behind every linear layer.
//
// W is stored as PyTorch stores a linear layer's weight, [out x in] row-major. Packing (once, at load)
// rewrites W^T as panels of `panel_width` output columns, each panel K rows of contiguous floats, padded
// with zeros, so the micro-kernel streams one panel while it keeps a 6 x panel_width block of C in
// registers (12 vector accumulators). Cache blocking: a panel (K x panel_width floats: 32 KiB for
// K = 256 with AVX-512) stays in L1/L2 while every row block of A passes over it; A itself (M x K, the
// tokens of one window) lives in L2. The sums run over k in order, so a result does not depend on
// how the rows were blocked.
#pragma once

#include <s2m/nn/detail/vec.hpp>

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

namespace s2m::nn {

/// What gemm does with the product before it stores it.
enum class epilogue {
    store,       ///< C = A W^T + b
    relu,        ///< C = max(A W^T + b, 0)
    accumulate,  ///< C += A W^T + b (residual connections)
};

/// A weight matrix [rows x cols] (rows = outputs) packed for gemm, with its bias.
class packed_matrix {
public:
    static constexpr std::size_t panel_width = 2 * detail::lanes;

    packed_matrix() = default;
    /// `weight` is [outputs x inputs] row-major; `bias` has `outputs` floats or is empty (zero).
    packed_matrix(std::span<const float> weight, std::size_t outputs, std::size_t inputs,
                  std::span<const float> bias = {})
        : outputs_(outputs), inputs_(inputs), panels_((outputs + panel_width - 1) / panel_width),
          data_(panels_ * panel_width * inputs, 0.0f), bias_(panels_ * panel_width, 0.0f) {
        for (std::size_t n = 0; n < outputs; ++n) {
            float* col = data_.data() + (n / panel_width) * panel_width * inputs + n % panel_width;
            const float* w = weight.data() + n * inputs;
            for (std::size_t k = 0; k < inputs; ++k) col[k * panel_width] = w[k];
        }
        std::copy(bias.begin(), bias.end(), bias_.begin());
    }

    std::size_t outputs() const noexcept { return outputs_; }
    std::size_t inputs() const noexcept { return inputs_; }
    std::size_t panels() const noexcept { return panels_; }
    const float* panel(std::size_t p) const noexcept { return data_.data() + p * panel_width * inputs_; }
    const float* bias(std::size_t p) const noexcept { return bias_.data() + p * panel_width; }

private:
    std::size_t outputs_ = 0, inputs_ = 0, panels_ = 0;
    std::vector<float> data_, bias_;
};

namespace detail {

inline constexpr std::size_t gemm_rows = 6;

template <std::size_t MR, epilogue E>
inline void gemm_block(const float* a, std::size_t lda, const float* panel, std::size_t k,
                       const float* bias, float* c, std::size_t ldc, std::size_t columns) noexcept {
    constexpr std::size_t NR = packed_matrix::panel_width;
    vf acc0[MR], acc1[MR];
    const vf b0 = loadu(bias), b1 = loadu(bias + lanes);
    for (std::size_t r = 0; r < MR; ++r) acc0[r] = b0, acc1[r] = b1;
    std::size_t kk = 0;
#if defined(__wasm_simd128__) && defined(__clang__)
    // WebAssembly: four values of each row in one load, then a lane shuffle per step, instead of a
    // scalar load and a splat per step (V8 emits two instructions for f32x4.splat of a load).
    for (; kk + 4 <= k; kk += 4) {
        vf x4[MR];
        for (std::size_t r = 0; r < MR; ++r) x4[r] = loadu(a + r * lda + kk);
#define S2M_NN_GEMM_STEP(L)                                                                  \
    {                                                                                        \
        const vf w0 = loadu(panel + (kk + L) * NR), w1 = loadu(panel + (kk + L) * NR + lanes); \
        for (std::size_t r = 0; r < MR; ++r) {                                               \
            const vf x = __builtin_shufflevector(x4[r], x4[r], L, L, L, L);                  \
            acc0[r] = fmadd(x, w0, acc0[r]);                                                 \
            acc1[r] = fmadd(x, w1, acc1[r]);                                                 \
        }                                                                                    \
    }
        S2M_NN_GEMM_STEP(0) S2M_NN_GEMM_STEP(1) S2M_NN_GEMM_STEP(2) S2M_NN_GEMM_STEP(3)
#undef S2M_NN_GEMM_STEP
    }
#endif
    for (; kk < k; ++kk) {
        const vf w0 = loadu(panel + kk * NR), w1 = loadu(panel + kk * NR + lanes);
        for (std::size_t r = 0; r < MR; ++r) {
            const vf x = splat(a[r * lda + kk]);
            acc0[r] = fmadd(x, w0, acc0[r]);
            acc1[r] = fmadd(x, w1, acc1[r]);
        }
    }
    for (std::size_t r = 0; r < MR; ++r) {
        float* out = c + r * ldc;
        if constexpr (E == epilogue::relu) {
            acc0[r] = vmax(acc0[r], vf{});
            acc1[r] = vmax(acc1[r], vf{});
        }
        if (columns == NR) {
            if constexpr (E == epilogue::accumulate) {
                acc0[r] += loadu(out);
                acc1[r] += loadu(out + lanes);
            }
            storeu(out, acc0[r]);
            storeu(out + lanes, acc1[r]);
        } else {
            float tmp[NR];
            storeu(tmp, acc0[r]);
            storeu(tmp + lanes, acc1[r]);
            for (std::size_t j = 0; j < columns; ++j) {
                if constexpr (E == epilogue::accumulate) out[j] += tmp[j];
                else out[j] = tmp[j];
            }
        }
    }
}

template <epilogue E>
inline void gemm_rows_tail(std::size_t rows, const float* a, std::size_t lda, const float* panel,
                           std::size_t k, const float* bias, float* c, std::size_t ldc,
                           std::size_t columns) noexcept {
    switch (rows) {
        case 1: gemm_block<1, E>(a, lda, panel, k, bias, c, ldc, columns); break;
        case 2: gemm_block<2, E>(a, lda, panel, k, bias, c, ldc, columns); break;
        case 3: gemm_block<3, E>(a, lda, panel, k, bias, c, ldc, columns); break;
        case 4: gemm_block<4, E>(a, lda, panel, k, bias, c, ldc, columns); break;
        case 5: gemm_block<5, E>(a, lda, panel, k, bias, c, ldc, columns); break;
        default: break;
    }
}

template <epilogue E>
inline void gemm_impl(const float* a, std::size_t m, std::size_t lda, const packed_matrix& w, float* c,
                      std::size_t ldc) noexcept {
    constexpr std::size_t NR = packed_matrix::panel_width;
    const std::size_t k = w.inputs();
    for (std::size_t p = 0; p < w.panels(); ++p) {
        const std::size_t columns = std::min(NR, w.outputs() - p * NR);
        const float* panel = w.panel(p);
        const float* bias = w.bias(p);
        float* cp = c + p * NR;
        std::size_t i = 0;
        for (; i + gemm_rows <= m; i += gemm_rows)
            gemm_block<gemm_rows, E>(a + i * lda, lda, panel, k, bias, cp + i * ldc, ldc, columns);
        if (i < m) gemm_rows_tail<E>(m - i, a + i * lda, lda, panel, k, bias, cp + i * ldc, ldc, columns);
    }
}

}  // namespace detail

/// C[m x w.outputs()] (row stride ldc) from A[m x w.inputs()] (row stride lda): C = A W^T + b, then
/// the epilogue. A and C must not overlap.
inline void gemm(const float* a, std::size_t m, std::size_t lda, const packed_matrix& w, float* c,
                 std::size_t ldc, epilogue e = epilogue::store) noexcept {
    switch (e) {
        case epilogue::store: detail::gemm_impl<epilogue::store>(a, m, lda, w, c, ldc); break;
        case epilogue::relu: detail::gemm_impl<epilogue::relu>(a, m, lda, w, c, ldc); break;
        case epilogue::accumulate: detail::gemm_impl<epilogue::accumulate>(a, m, lda, w, c, ldc); break;
    }
}

}  // namespace s2m::nn
