// Eight-lane float kernels shared by the indices: squared distances and box lower bounds.
//
// GCC and Clang (Emscripten included) get vector extensions, which become AVX, two SSE or two wasm
// SIMD operations as the target allows; other compilers get plain loops with the same lane order.
// Helpers take and return vectors by reference only: passing 32-byte vectors by value warns (-Wpsabi)
// when AVX is off. A distance is summed as eight lanes (lane l holds dimensions l, l+8, ...) reduced in a
// fixed order, so one index computes the same float for the same two points every time, and a box bound
// computed the same way never exceeds the distance of a point inside the box.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if (defined(__GNUC__) || defined(__clang__)) && defined(__AVX__)
#include <immintrin.h>
#endif

namespace s2m::match::detail {

inline constexpr std::size_t lanes = 8;
/// Rows of the indices' own copies are padded with zeros to whole blocks of eight.
constexpr std::size_t padded_dim(std::size_t d) noexcept { return (d + lanes - 1) / lanes * lanes; }

#if defined(__GNUC__) || defined(__clang__)
typedef float f8 __attribute__((vector_size(32)));

typedef std::int32_t i8 __attribute__((vector_size(32)));

inline void load(f8& v, const float* p) noexcept { std::memcpy(&v, p, sizeof v); }
inline void zero(f8& v) noexcept { v = f8{}; }
inline void broadcast(f8& v, float x) noexcept { v = f8{x, x, x, x, x, x, x, x}; }
inline float lane(const f8& v, int i) noexcept { return v[i]; }
/// v = base + codes * scale, for 8 byte codes.
inline void dequantize(f8& v, const std::uint8_t* codes, float base, float scale) noexcept {
#if defined(__AVX2__)
    // GCC scalarises the byte -> float conversion of vector extensions; the intrinsics do not.
    const __m256 f = _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(codes))));
    std::memcpy(&v, &f, sizeof v);
    v = v * scale + base;
#else
    typedef std::uint8_t b8 __attribute__((vector_size(8)));
    b8 c;
    std::memcpy(&c, codes, sizeof c);
    v = __builtin_convertvector(__builtin_convertvector(c, i8), f8) * scale + base;
#endif
}
/// Whether any lane is <= limit (a lane still in the running).
inline bool any_le(const f8& v, float limit) noexcept {
#if defined(__AVX__)
    __m256 m;
    std::memcpy(&m, &v, sizeof m);
    return _mm256_movemask_ps(_mm256_cmp_ps(m, _mm256_set1_ps(limit), _CMP_LE_OQ)) != 0;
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
inline void load(f8& v, const float* p) noexcept { std::memcpy(v.v, p, sizeof v.v); }
inline void zero(f8& v) noexcept { v = f8{}; }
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

/// Asks for the cache lines of [p, p + bytes) ahead of use: a search knows which boxes and runs it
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

/// Squared distance of two padded rows.
template <std::size_t Blocks>
inline float distance2(const float* a, const float* b, block_count<Blocks> blocks) noexcept {
    f8 acc, x, y;
    zero(acc);
    for (std::size_t i = 0; i < blocks.get(); ++i) {
        load(x, a + i * lanes);
        load(y, b + i * lanes);
        add_sq_diff(acc, x, y);
    }
    return hsum(acc);
}

/// Squared distance of two padded rows, abandoned once a partial sum exceeds `limit` (then the partial
/// sum is returned: it is > limit and <= the full distance, as float sums of non-negative terms only
/// grow). The check runs after each `every` blocks: the early dimensions, where indices put most of
/// the variance, decide most rejections.
template <std::size_t Blocks>
inline float distance2_until(const float* a, const float* b, block_count<Blocks> blocks, float limit,
                             std::size_t every = 2) noexcept {
    f8 acc, x, y;
    zero(acc);
    std::size_t i = 0;
    const std::size_t n = blocks.get();
    while (i < n) {
        const std::size_t stop = i + every < n ? i + every : n;
        for (; i < stop; ++i) {
            load(x, a + i * lanes);
            load(y, b + i * lanes);
            add_sq_diff(acc, x, y);
        }
        const float partial = hsum(acc);
        if (partial > limit) return partial;
    }
    return hsum(acc);
}

/// Lower bound of the squared distance from padded row q to any point in the box [lo, hi], abandoned
/// like distance2_until.
template <std::size_t Blocks>
inline float box_bound_until(const float* lo, const float* hi, const float* q, block_count<Blocks> blocks,
                             float limit, std::size_t every = 2) noexcept {
    f8 acc, l, h, x;
    zero(acc);
    std::size_t i = 0;
    const std::size_t n = blocks.get();
    while (i < n) {
        const std::size_t stop = i + every < n ? i + every : n;
        for (; i < stop; ++i) {
            load(l, lo + i * lanes);
            load(h, hi + i * lanes);
            load(x, q + i * lanes);
            add_sq_gap(acc, l, h, x);
        }
        const float partial = hsum(acc);
        if (partial > limit) return partial;
    }
    return hsum(acc);
}

}  // namespace s2m::match::detail
