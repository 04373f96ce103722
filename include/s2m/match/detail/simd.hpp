// Eight-lane float kernels shared by the indices: squared distances and box lower bounds.
//
// x86 with AVX, and other targets of GCC and Clang (Emscripten's wasm SIMD, ARM), get vector
// extensions (plus a few AVX intrinsics where GCC's code for the extensions is poor); x86 without AVX
// gets SSE2 intrinsics; other compilers, or S2M_MATCH_PORTABLE_SIMD, get plain loops with the same lanes. Helpers
// take and return vectors by reference only: passing 32-byte vectors by value warns (-Wpsabi) when AVX is
// off. Every sum is made in a fixed order, so an index computes the same float for the same two points
// every time (exact ties stay ties), and a box bound summed like a distance never exceeds the distance of
// a point inside the box.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if (defined(__GNUC__) || defined(__clang__)) && defined(__SSE2__) && !defined(S2M_MATCH_PORTABLE_SIMD)
#include <immintrin.h>
#endif
#if defined(__wasm_simd128__) && !defined(S2M_MATCH_PORTABLE_SIMD)
#include <wasm_simd128.h>
#endif

namespace s2m::match::detail {

inline constexpr std::size_t lanes = 8;
/// Rows of the indices' own copies are padded with zeros to whole blocks of eight.
constexpr std::size_t padded_dim(std::size_t d) noexcept { return (d + lanes - 1) / lanes * lanes; }

#if defined(__SSE2__) && !defined(__AVX__) && !defined(S2M_MATCH_PORTABLE_SIMD)
// x86 without AVX: two SSE registers, written out, since GCC lowers 32-byte vector extensions to SSE
// through the stack (spills everywhere: the box tree ran 10x slower than with AVX).
struct f8 {
    __m128 lo, hi;
};
inline void load(f8& v, const void* p) noexcept {
    v.lo = _mm_loadu_ps(static_cast<const float*>(p));
    v.hi = _mm_loadu_ps(static_cast<const float*>(p) + 4);
}
inline void zero(f8& v) noexcept { v.lo = v.hi = _mm_setzero_ps(); }
inline void add(f8& a, const f8& b) noexcept {
    a.lo = _mm_add_ps(a.lo, b.lo);
    a.hi = _mm_add_ps(a.hi, b.hi);
}
inline void broadcast(f8& v, float x) noexcept { v.lo = v.hi = _mm_set1_ps(x); }
inline float lane(const f8& v, int i) noexcept {
    alignas(16) float t[8];
    _mm_store_ps(t, v.lo);
    _mm_store_ps(t + 4, v.hi);
    return t[i];
}
inline void dequantize(f8& v, const std::uint8_t* codes, float base, float scale) noexcept {
    const __m128i zero = _mm_setzero_si128();
    const __m128i words = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(codes)), zero);
    const __m128 s = _mm_set1_ps(scale), b = _mm_set1_ps(base);
    v.lo = _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(words, zero)), s), b);
    v.hi = _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(_mm_unpackhi_epi16(words, zero)), s), b);
}
inline bool any_le(const f8& v, float limit) noexcept {
    const __m128 l = _mm_set1_ps(limit);
    return _mm_movemask_ps(_mm_or_ps(_mm_cmple_ps(v.lo, l), _mm_cmple_ps(v.hi, l))) != 0;
}
inline void add_sq_diff(f8& acc, const f8& a, const f8& b) noexcept {
    const __m128 dl = _mm_sub_ps(a.lo, b.lo), dh = _mm_sub_ps(a.hi, b.hi);
    acc.lo = _mm_add_ps(acc.lo, _mm_mul_ps(dl, dl));
    acc.hi = _mm_add_ps(acc.hi, _mm_mul_ps(dh, dh));
}
inline void add_weighted_sq_diff(f8& acc, const f8& a, const f8& b, const f8& w) noexcept {
    const __m128 dl = _mm_sub_ps(a.lo, b.lo), dh = _mm_sub_ps(a.hi, b.hi);
    acc.lo = _mm_add_ps(acc.lo, _mm_mul_ps(w.lo, _mm_mul_ps(dl, dl)));
    acc.hi = _mm_add_ps(acc.hi, _mm_mul_ps(w.hi, _mm_mul_ps(dh, dh)));
}
inline void add_sq_gap(f8& acc, const f8& lo, const f8& hi, const f8& q) noexcept {
    const __m128 z = _mm_setzero_ps();
    const __m128 gl = _mm_max_ps(_mm_max_ps(_mm_sub_ps(lo.lo, q.lo), _mm_sub_ps(q.lo, hi.lo)), z);
    const __m128 gh = _mm_max_ps(_mm_max_ps(_mm_sub_ps(lo.hi, q.hi), _mm_sub_ps(q.hi, hi.hi)), z);
    acc.lo = _mm_add_ps(acc.lo, _mm_mul_ps(gl, gl));
    acc.hi = _mm_add_ps(acc.hi, _mm_mul_ps(gh, gh));
}
#elif (defined(__GNUC__) || defined(__clang__)) && !defined(S2M_MATCH_PORTABLE_SIMD)
typedef float f8 __attribute__((vector_size(32)));

typedef std::int32_t i8 __attribute__((vector_size(32)));

inline void load(f8& v, const void* p) noexcept { std::memcpy(&v, p, sizeof v); }
inline void zero(f8& v) noexcept { v = f8{}; }
inline void add(f8& a, const f8& b) noexcept { a += b; }
inline void broadcast(f8& v, float x) noexcept { v = f8{x, x, x, x, x, x, x, x}; }
inline float lane(const f8& v, int i) noexcept { return v[i]; }
/// v = base + codes * scale, for 8 byte codes. GCC (x86) and Clang 14 (wasm) scalarise the byte ->
/// float conversion of vector extensions (eight scalar conversions), so those get intrinsics.
inline void dequantize(f8& v, const std::uint8_t* codes, float base, float scale) noexcept {
#if defined(__AVX2__)
    const __m256 f = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(codes))));
    std::memcpy(&v, &f, sizeof v);
#elif defined(__AVX__)
    const __m128i zero = _mm_setzero_si128();
    const __m128i words = _mm_unpacklo_epi8(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(codes)), zero);
    const __m128 f[2] = {_mm_cvtepi32_ps(_mm_unpacklo_epi16(words, zero)),
                         _mm_cvtepi32_ps(_mm_unpackhi_epi16(words, zero))};
    std::memcpy(&v, f, sizeof v);
#elif defined(__wasm_simd128__)
    const v128_t words = wasm_u16x8_extend_low_u8x16(wasm_v128_load64_zero(codes));
    const v128_t f[2] = {wasm_f32x4_convert_i32x4(wasm_u32x4_extend_low_u16x8(words)),
                         wasm_f32x4_convert_i32x4(wasm_u32x4_extend_high_u16x8(words))};
    std::memcpy(&v, f, sizeof v);
#else
    typedef std::uint8_t b8 __attribute__((vector_size(8)));
    b8 c;
    std::memcpy(&c, codes, sizeof c);
    v = __builtin_convertvector(__builtin_convertvector(c, i8), f8);
#endif
    v = v * scale + base;
}
/// Whether any lane is <= limit (a lane still in the running).
inline bool any_le(const f8& v, float limit) noexcept {
#if defined(__AVX__)
    __m256 m;
    std::memcpy(&m, &v, sizeof m);
    return _mm256_movemask_ps(_mm256_cmp_ps(m, _mm256_set1_ps(limit), _CMP_LE_OQ)) != 0;
#elif defined(__wasm_simd128__)
    v128_t m[2];
    std::memcpy(m, &v, sizeof m);
    const v128_t l = wasm_f32x4_splat(limit);
    return wasm_v128_any_true(wasm_v128_or(wasm_f32x4_le(m[0], l), wasm_f32x4_le(m[1], l)));
#else
    const i8 le = v <= limit;
    std::int32_t any = 0;
    for (int i = 0; i < 8; ++i) any |= le[i];
    return any != 0;
#endif
}
/// acc += (a - b)^2
inline void add_sq_diff(f8& acc, const f8& a, const f8& b) noexcept {
    const f8 d = a - b;
    acc += d * d;
}
/// acc += w (a - b)^2
inline void add_weighted_sq_diff(f8& acc, const f8& a, const f8& b, const f8& w) noexcept {
    const f8 d = a - b;
    acc += w * (d * d);
}
/// acc += gap^2, gap = how far q lies outside [lo, hi] (0 inside).
inline void add_sq_gap(f8& acc, const f8& lo, const f8& hi, const f8& q) noexcept {
    const f8 below = lo - q, above = q - hi;
    f8 gap = below > above ? below : above;
    gap = gap > 0.0f ? gap : f8{};
    acc += gap * gap;
}
#else
struct f8 {
    float v[lanes];
};
inline void load(f8& v, const void* p) noexcept { std::memcpy(v.v, p, sizeof v.v); }
inline void zero(f8& v) noexcept { v = f8{}; }
inline void add(f8& a, const f8& b) noexcept {
    for (std::size_t i = 0; i < lanes; ++i) a.v[i] += b.v[i];
}
inline void broadcast(f8& v, float x) noexcept {
    for (auto& e : v.v) e = x;
}
inline float lane(const f8& v, int i) noexcept { return v.v[i]; }
inline void dequantize(f8& v, const std::uint8_t* codes, float base, float scale) noexcept {
    for (std::size_t i = 0; i < lanes; ++i) v.v[i] = static_cast<float>(codes[i]) * scale + base;
}
inline bool any_le(const f8& v, float limit) noexcept {
    bool any = false;
    for (float e : v.v) any |= e <= limit;
    return any;
}
inline void add_sq_diff(f8& acc, const f8& a, const f8& b) noexcept {
    for (std::size_t i = 0; i < lanes; ++i) {
        const float d = a.v[i] - b.v[i];
        acc.v[i] += d * d;
    }
}
inline void add_weighted_sq_diff(f8& acc, const f8& a, const f8& b, const f8& w) noexcept {
    for (std::size_t i = 0; i < lanes; ++i) {
        const float d = a.v[i] - b.v[i];
        acc.v[i] += w.v[i] * (d * d);
    }
}
inline void add_sq_gap(f8& acc, const f8& lo, const f8& hi, const f8& q) noexcept {
    for (std::size_t i = 0; i < lanes; ++i) {
        const float below = lo.v[i] - q.v[i], above = q.v[i] - hi.v[i];
        const float gap = below > 0.0f ? below : above > 0.0f ? above : 0.0f;
        acc.v[i] += gap * gap;
    }
}
#endif

/// Asks for the cache lines of [p, p + bytes) ahead of use: a search knows which nodes and leaves it
/// will read next, and overlapping their memory latency is much of its speed.
inline void prefetch(const void* p, std::size_t bytes) noexcept {
#if defined(__GNUC__) || defined(__clang__)
    const char* c = static_cast<const char*>(p);
    for (std::size_t off = 0; off < bytes; off += 64) __builtin_prefetch(c + off);
#else
    (void)p;
    (void)bytes;
#endif
}

/// sum = (a[0] + a[1]) + (a[2] + a[3]): four accumulators break the chain of dependent additions.
inline void combine(f8& sum, const f8 (&a)[4]) noexcept {
    f8 t;
    sum = a[0];
    add(sum, a[1]);
    t = a[2];
    add(t, a[3]);
    add(sum, t);
}

/// The lanes' sum, always in this order.
inline float hsum(const f8& v) noexcept {
    return ((lane(v, 0) + lane(v, 4)) + (lane(v, 2) + lane(v, 6))) +
           ((lane(v, 1) + lane(v, 5)) + (lane(v, 3) + lane(v, 7)));
}

/// Blocks of eight in a padded row: the template constant when the dimension is fixed (loops unroll),
/// else the run-time count.
template <std::size_t Blocks> struct block_count {
    constexpr explicit block_count(std::size_t) noexcept {}
    static constexpr std::size_t value = Blocks;
    constexpr std::size_t get() const noexcept { return Blocks; }
};
template <> struct block_count<0> {
    explicit block_count(std::size_t n) noexcept : n_(n) {}
    std::size_t get() const noexcept { return n_; }
    std::size_t n_;
};

/// Squared distance of two padded rows (dimension d in lane d % 8), abandoned once a partial sum
/// exceeds `limit` (then the partial sum is returned: it is > limit and <= the full distance, as float
/// sums of non-negative terms only grow). Checked every `every` blocks.
template <std::size_t Blocks>
inline float distance2_until(const float* a, const float* b, block_count<Blocks> blocks, float limit,
                             std::size_t every = 2) noexcept {
    f8 acc, x, y;
    zero(acc);
    std::size_t i = 0;
    const std::size_t n = blocks.get();
    float partial = 0.0f;
    while (i < n) {
        const std::size_t stop = i + every < n ? i + every : n;
        for (; i < stop; ++i) {
            load(x, a + i * lanes);
            load(y, b + i * lanes);
            add_sq_diff(acc, x, y);
        }
        partial = hsum(acc);
        if (partial > limit) break;
    }
    return partial;
}

}  // namespace s2m::match::detail
