// Synthetic point sets for the matcher's tests and benchmark.
//
// `synthetic_motion` mimics motion-matching features (the real database comes later): many short clips
// (60-260 frames at 30 fps, like the Bandai takes), each a smooth trajectory through a low-dimensional
// latent motion (gait cycles or one-off gestures, per content and style), mapped to correlated feature
// groups in the default layout: foot/hips positions and velocities (15), head/hand positions and
// velocities (18), future trajectory positions and facings at +10/+20/+30 frames (12), and any extra
// dimensions as a smooth "learned code". Every dimension is z-scored over the set; the group weights are
// separate, as the index takes them. Queries come from held-out clips, and like a controller's, combine
// one frame's pose features with the trajectory features of another frame.
//
// Everything is computed from a seed with our own generator, so a seed gives the same points everywhere.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace s2m::bench {

/// splitmix64 with Box-Muller normals: tiny, portable and deterministic across standard libraries.
class rng {
public:
    explicit rng(std::uint64_t seed) : s_(seed) {}
    std::uint64_t next() {
        std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }   // [0, 1)
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)); }
    double normal() {
        const double u = 1.0 - uniform(), v = uniform();
        return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
    }

private:
    std::uint64_t s_;
};

struct point_set {
    std::size_t dim = 0;
    std::vector<float> points;                 // size() x dim, row-major
    std::vector<std::uint32_t> clip_begin;     // first point of each clip, then size() (motion sets only)
    std::size_t size() const { return dim ? points.size() / dim : 0; }
    const float* row(std::size_t i) const { return points.data() + i * dim; }
};

struct synthetic_set {
    point_set set;        // the searched points
    point_set queries;    // query vectors (clip_begin empty)
    std::vector<float> weights;   // one per dimension, by feature group
};

/// Uniform points in [lo, hi)^dim.
inline point_set uniform_points(std::size_t n, std::size_t dim, std::uint64_t seed, double lo = -1.0,
                                double hi = 1.0) {
    rng r(seed);
    point_set s;
    s.dim = dim;
    s.points.resize(n * dim);
    for (auto& v : s.points) v = static_cast<float>(r.uniform(lo, hi));
    return s;
}

namespace detail {

// Latent channels per body part, as a skeleton has them: a joint moves with its own limb (and the
// spine or root), so a gesture moves a few feature dimensions and leaves the others still. That
// sparsity is what makes axis-aligned boxes over runs of frames tight on real features.
inline constexpr std::size_t latent_dim = 16;
enum part : std::size_t { leg_l, leg_r, spine, arm_l, arm_r, root, parts };
inline constexpr std::size_t part_begin[parts + 1] = {0, 3, 6, 8, 11, 14, 16};
inline constexpr std::size_t contents = 12, styles = 8;   // like ds2: ~30 takes of each pair
inline constexpr double fps = 30.0;
/// The parts that move each of the 6 feature joints: feet, hips, head, hands.
inline constexpr std::size_t joint_parts[6][2] = {{leg_l, root}, {leg_r, root}, {root, spine},
                                                  {spine, spine}, {arm_l, spine}, {arm_r, spine}};

struct motion_model {
    struct content {
        bool periodic;
        double freq;                                   // Hz
        double amp[latent_dim][3], phase[latent_dim][3];   // three harmonics per latent channel
        double speed, turn;                            // m/s, rad/s
        double wobble;                                 // rad: the hips sway with the gait
    };
    struct style {
        double amp[latent_dim], offset[latent_dim], freq, speed;
    };
    content c[contents];
    style s[styles];
    // Joint positions: base + A z + B tanh(z), for feet, hips, head, hands (6 joints x 3).
    double base[18], a[18][latent_dim], b[18][latent_dim];
    std::vector<double> learned_a, learned_b;   // extra dims x latent_dim

    motion_model(std::uint64_t seed, std::size_t extra) {
        rng r(seed);
        for (auto& k : c) {
            k.periodic = r.uniform() < 0.7;
            k.freq = r.uniform(0.45, 1.0);
            k.wobble = r.uniform(0.05, 0.25);
            // Gaits move every part; a gesture one or two, the rest barely.
            double activity[parts];
            for (auto& level : activity) level = k.periodic ? r.uniform(0.5, 1.0) : 0.08;
            if (!k.periodic)
                for (int g = 0; g < 2; ++g) activity[r.below(parts)] = 1.0;
            for (std::size_t p = 0; p < parts; ++p)
                for (std::size_t l = part_begin[p]; l < part_begin[p + 1]; ++l)
                    for (int h = 0; h < 3; ++h) {
                        k.amp[l][h] = activity[p] * r.normal() / ((h + 1) * std::sqrt(h + 1.0));
                        k.phase[l][h] = r.uniform(0.0, 2.0 * std::numbers::pi);
                    }
            const bool locomotion = r.uniform() < 0.6;
            k.speed = locomotion ? r.uniform(0.5, 3.5) : r.uniform(0.0, 0.2);
            k.turn = locomotion && r.uniform() < 0.3 ? r.uniform(-1.0, 1.0) : 0.0;
        }
        for (auto& k : s) {
            for (std::size_t l = 0; l < latent_dim; ++l) {
                k.amp[l] = r.uniform(0.6, 1.4);
                k.offset[l] = 0.3 * r.normal();
            }
            k.freq = r.uniform(0.85, 1.2);
            k.speed = r.uniform(0.7, 1.3);
        }
        for (std::size_t j = 0; j < 18; ++j) {
            base[j] = r.normal();
            for (std::size_t l = 0; l < latent_dim; ++l) {
                const auto* jp = joint_parts[j / 3];
                const bool own = (l >= part_begin[jp[0]] && l < part_begin[jp[0] + 1]);
                const bool carried = (l >= part_begin[jp[1]] && l < part_begin[jp[1] + 1]);
                const double scale = own ? 1.0 : carried ? 0.4 : 0.0;
                a[j][l] = 0.3 * scale * r.normal();
                b[j][l] = 0.15 * scale * r.normal();
            }
        }
        learned_a.resize(extra * latent_dim);
        learned_b.resize(extra * latent_dim);
        for (auto& v : learned_a) v = 0.4 * r.normal();
        for (auto& v : learned_b) v = 0.2 * r.normal();
    }
};

/// One clip's raw (not z-scored) features, appended to `out`.
inline void append_clip(const motion_model& m, rng& r, std::size_t frames, std::size_t dim,
                        std::vector<double>& out) {
    const auto& k = m.c[r.below(contents)];
    const auto& st = m.s[r.below(styles)];
    const double freq = k.freq * st.freq * r.uniform(0.9, 1.1);
    const double t0 = r.uniform(0.0, 10.0);
    double jitter[latent_dim], bump_c[latent_dim][3], bump_w[latent_dim][3];
    for (std::size_t l = 0; l < latent_dim; ++l) {
        jitter[l] = 1.0 + 0.1 * r.normal();
        for (int h = 0; h < 3; ++h) {
            bump_c[l][h] = r.uniform(0.0, static_cast<double>(frames));
            bump_w[l][h] = r.uniform(10.0, 40.0);
        }
    }
    const double dt = 1.0 / fps;
    // Slow variation within a take (0.05-0.5 Hz): smooth, so velocities stay smooth as in motion capture.
    double drift_f[latent_dim + 2][2], drift_p[latent_dim + 2][2];
    for (auto& row : drift_f) for (auto& v : row) v = r.uniform(0.05, 0.5);
    for (auto& row : drift_p) for (auto& v : row) v = r.uniform(0.0, 2.0 * std::numbers::pi);
    auto drift = [&](std::size_t l, double t) {
        return std::sin(2.0 * std::numbers::pi * drift_f[l][0] * t + drift_p[l][0]) +
               0.5 * std::sin(2.0 * std::numbers::pi * drift_f[l][1] * t + drift_p[l][1]);
    };
    // The trajectory needs 30 frames beyond each one: simulate them and clamp (as extractors do at clip ends).
    const std::size_t sim = frames + 31;
    std::vector<double> z(sim * latent_dim), heading(sim), speed(sim);
    double h = 0.0;
    for (std::size_t f = 0; f < sim; ++f) {
        const std::size_t fc = std::min(f, frames - 1);
        const double t = t0 + static_cast<double>(fc) * dt;
        for (std::size_t l = 0; l < latent_dim; ++l) {
            double v = 0.0;
            for (int hh = 0; hh < 3; ++hh) {
                if (k.periodic) {
                    v += k.amp[l][hh] * std::sin(2.0 * std::numbers::pi * freq * (hh + 1) * t + k.phase[l][hh]);
                } else {
                    const double x = (static_cast<double>(fc) - bump_c[l][hh]) / bump_w[l][hh];
                    v += 2.0 * k.amp[l][hh] * std::exp(-0.5 * x * x);
                }
            }
            z[f * latent_dim + l] = st.amp[l] * jitter[l] * v + st.offset[l] + 0.15 * drift(l, t);
        }
        speed[f] = std::max(0.0, k.speed * st.speed * (1.0 + 0.1 * drift(latent_dim, t)));
        // The facing sways with the gait (as the hips do), so the trajectory features move every frame.
        heading[f] = h + (k.periodic ? k.wobble * std::sin(2.0 * std::numbers::pi * freq * t + k.phase[0][0]) : 0.0);
        h += (k.turn + 0.3 * drift(latent_dim + 1, t)) * dt;
    }
    auto joint = [&](std::size_t f, std::size_t j) {
        const double* zf = &z[f * latent_dim];
        double v = m.base[j];
        for (std::size_t l = 0; l < latent_dim; ++l) v += m.a[j][l] * zf[l] + m.b[j][l] * std::tanh(zf[l]);
        return v;
    };
    const std::size_t extra = dim > 45 ? dim - 45 : 0;
    for (std::size_t f = 0; f < frames; ++f) {
        const std::size_t fp = f == 0 ? 0 : f - 1, fn = f + 1;   // central differences
        const double span = static_cast<double>(fn - fp) * dt;
        auto pos = [&](std::size_t j) { out.push_back(joint(f, j)); };
        auto vel = [&](std::size_t j, bool add_root) {
            out.push_back((joint(fn, j) - joint(fp, j)) / span + (add_root && j % 3 == 2 ? speed[f] : 0.0));
        };
        // Lower body (15): feet positions, feet velocities, hips velocity.
        for (std::size_t j = 0; j < 6; ++j) pos(j);
        for (std::size_t j = 0; j < 6; ++j) vel(j, true);
        for (std::size_t j = 6; j < 9; ++j) vel(j, true);
        // Upper body (18): head, hands positions and velocities.
        for (std::size_t j = 9; j < 18; ++j) pos(j);
        for (std::size_t j = 9; j < 18; ++j) vel(j, false);
        // Trajectory (12): ground positions at +10, +20, +30 in the current frame, then facings.
        double px[3], pz[3], fx[3], fz[3];
        double x = 0.0, zz = 0.0;
        for (std::size_t i = 1; i <= 30; ++i) {
            const double dh = heading[f + i] - heading[f];
            x += speed[f + i] * dt * std::sin(dh);
            zz += speed[f + i] * dt * std::cos(dh);
            if (i % 10 == 0) {
                px[i / 10 - 1] = x;
                pz[i / 10 - 1] = zz;
                fx[i / 10 - 1] = std::sin(dh);
                fz[i / 10 - 1] = std::cos(dh);
            }
        }
        for (int i = 0; i < 3; ++i) { out.push_back(px[i]); out.push_back(pz[i]); }
        for (int i = 0; i < 3; ++i) { out.push_back(fx[i]); out.push_back(fz[i]); }
        // Learned code: smooth functions of the latent motion.
        const double* zf = &z[f * latent_dim];
        for (std::size_t e = 0; e < extra; ++e) {
            double v = 0.0;
            for (std::size_t l = 0; l < latent_dim; ++l)
                v += m.learned_a[e * latent_dim + l] * zf[l] + m.learned_b[e * latent_dim + l] * std::tanh(2.0 * zf[l]);
            out.push_back(v);
        }
    }
}

inline void append_clips(const motion_model& m, rng& r, std::size_t n, std::size_t dim,
                         std::vector<double>& raw, std::vector<std::uint32_t>* clip_begin) {
    std::size_t made = 0;
    while (made < n) {
        const std::size_t frames = std::min<std::size_t>(n - made, 60 + r.below(201));
        if (clip_begin) clip_begin->push_back(static_cast<std::uint32_t>(made));
        append_clip(m, r, frames, dim, raw);
        made += frames;
    }
    if (clip_begin) clip_begin->push_back(static_cast<std::uint32_t>(made));
}

}  // namespace detail

/// `n` frames of motion-like features in `dim` >= 45 dimensions, and `query_count` controller queries.
inline synthetic_set synthetic_motion(std::size_t n, std::size_t query_count, std::size_t dim = 45,
                                      std::uint64_t seed = 1) {
    dim = std::max<std::size_t>(dim, 45);
    const detail::motion_model model(seed, dim - 45);
    rng r(seed * 7919 + 17);
    synthetic_set out;
    std::vector<double> raw, raw_q;
    raw.reserve(n * dim);
    detail::append_clips(model, r, n, dim, raw, &out.set.clip_begin);
    // Held-out clips for the queries: pose of one frame, trajectory of another.
    const std::size_t pool = std::max<std::size_t>(query_count * 4, 1000);
    detail::append_clips(model, r, pool, dim, raw_q, nullptr);

    // Z-score over the searched set.
    std::vector<double> mean(dim, 0.0), sd(dim, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t d = 0; d < dim; ++d) mean[d] += raw[i * dim + d];
    for (auto& v : mean) v /= static_cast<double>(std::max<std::size_t>(n, 1));
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t d = 0; d < dim; ++d) sd[d] += (raw[i * dim + d] - mean[d]) * (raw[i * dim + d] - mean[d]);
    for (auto& v : sd) v = std::sqrt(v / static_cast<double>(std::max<std::size_t>(n, 1))) + 1e-9;
    auto zscore = [&](const std::vector<double>& in, std::vector<float>& dst) {
        dst.resize(in.size());
        for (std::size_t i = 0; i < in.size(); ++i)
            dst[i] = static_cast<float>((in[i] - mean[i % dim]) / sd[i % dim]);
    };
    out.set.dim = out.queries.dim = dim;
    zscore(raw, out.set.points);
    std::vector<float> pool_z;
    zscore(raw_q, pool_z);
    const std::size_t pool_n = pool_z.size() / dim;
    out.queries.points.resize(query_count * dim);
    for (std::size_t q = 0; q < query_count; ++q) {
        const std::size_t a = r.below(pool_n), b = r.below(pool_n);
        for (std::size_t d = 0; d < dim; ++d) {
            const bool trajectory = d >= 33 && d < 45;
            out.queries.points[q * dim + d] = pool_z[(trajectory ? b : a) * dim + d];
        }
    }
    // Group weights, fixed when the index is built.
    out.weights.resize(dim);
    for (std::size_t d = 0; d < dim; ++d)
        out.weights[d] = d < 15 ? 1.0f : d < 33 ? 0.75f : d < 45 ? 1.5f : 0.5f;
    return out;
}

}  // namespace s2m::bench
