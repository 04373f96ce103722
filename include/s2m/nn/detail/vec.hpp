// The float vector of the nn kernels: as wide as the target's SIMD registers (16 lanes with AVX-512,
// 8 with AVX, 4 otherwise: SSE2, wasm simd128, NEON), as a GCC/Clang vector extension, so one source
// compiles to every target. Fused multiply-add where the target has it (AVX2/AVX-512 FMA; wasm
// simd128 has none and gets a multiply and an add).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#if !defined(__GNUC__) && !defined(__clang__)
#error "s2m/nn needs GCC or Clang vector extensions"
#endif
#if defined(__FMA__) && !defined(S2M_NN_PORTABLE)
#include <immintrin.h>
#endif

namespace s2m::nn::detail {

#if defined(__AVX512F__) && !defined(S2M_NN_PORTABLE)
inline constexpr std::size_t lanes = 16;
#elif defined(__AVX__) && !defined(S2M_NN_PORTABLE)
inline constexpr std::size_t lanes = 8;
#else
inline constexpr std::size_t lanes = 4;
#endif

typedef float vf __attribute__((vector_size(lanes * sizeof(float))));
typedef std::int32_t vi __attribute__((vector_size(lanes * sizeof(float))));

constexpr std::size_t round_up(std::size_t n, std::size_t m) noexcept { return (n + m - 1) / m * m; }

inline vf loadu(const float* p) noexcept {
    vf v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void storeu(float* p, const vf& v) noexcept { std::memcpy(p, &v, sizeof v); }
template <std::size_t... I>
inline vf splat_impl(float x, std::index_sequence<I...>) noexcept {
    return vf{(void(I), x)...};
}
/// x in every lane (a broadcast; vf{} + x would cost an addition, as 0 + x is not x for x = -0).
inline vf splat(float x) noexcept { return splat_impl(x, std::make_index_sequence<lanes>{}); }

/// a * b + c, fused where the target can.
inline vf fmadd(const vf& a, const vf& b, const vf& c) noexcept {
#if defined(__FMA__) && !defined(S2M_NN_PORTABLE)
#if defined(__AVX512F__)
    return _mm512_fmadd_ps(a, b, c);
#else
    return _mm256_fmadd_ps(a, b, c);
#endif
#else
    return a * b + c;
#endif
}
inline vf vmax(const vf& a, const vf& b) noexcept { return a > b ? a : b; }

inline float hsum(const vf& v) noexcept {
    float s = 0.0f;
    for (std::size_t i = 0; i < lanes; ++i) s += v[i];
    return s;
}
inline float hmax(const vf& v) noexcept {
    float m = v[0];
    for (std::size_t i = 1; i < lanes; ++i) m = v[i] > m ? v[i] : m;
    return m;
}

/// e^x, lane by lane (Cephes' single-precision polynomial: relative error about 2e-7 on [-87, 88]);
/// inputs below -87.3 give 0, so masked attention logits of -1e9 vanish exactly.
inline vf vexp(vf x) noexcept {
    const vf hi = splat(88.3762626647949f), lo = splat(-87.3365447f);
    x = x < hi ? x : hi;
    const vi underflow = x < lo;
    x = x > lo ? x : lo;
    const vf fx = x * 1.44269504088896341f + 0.5f;
    vf n = __builtin_convertvector(__builtin_convertvector(fx, vi), vf);
    n += __builtin_convertvector(n > fx, vf);  // truncation toward zero -> floor (the mask is -1)
    vf r = x - n * 0.693359375f;
    r = r + n * 2.12194440e-4f;
    vf p = splat(1.9875691500e-4f);
    p = fmadd(p, r, splat(1.3981999507e-3f));
    p = fmadd(p, r, splat(8.3334519073e-3f));
    p = fmadd(p, r, splat(4.1665795894e-2f));
    p = fmadd(p, r, splat(1.6666665459e-1f));
    p = fmadd(p, r, splat(5.0000001201e-1f));
    p = fmadd(p, r * r, r + 1.0f);
    const vi bits = (__builtin_convertvector(n, vi) + 127) << 23;
    vf scale;
    std::memcpy(&scale, &bits, sizeof scale);
    const vf y = p * scale;
    return underflow ? vf{} : y;
}

}  // namespace s2m::nn::detail
