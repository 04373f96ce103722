// Random obstacle fields for tests and benchmarks: boxes and discs scattered in a rectangle.
// The caller passes the generator (seeded), and numbers are drawn from its raw 32-bit output, so a
// seed gives the same world with every standard library.
#pragma once

#include <s2m/path/world.hpp>

#include <cstdint>
#include <vector>

namespace s2m::path {

struct random_world_options {
    aabb bounds{{-25, -25}, {25, 25}};
    int count = 200;
    double min_size = 0.5;  ///< a box's sides and a disc's diameter, in [min_size, max_size]
    double max_size = 2.0;
    /// Obstacles are kept this far from these points (so that they stay free).
    std::vector<vec2> keep_clear;
    double clear_radius = 1.0;
};

/// `rng`: a std::mt19937 or anything whose operator() returns at least 32 random bits.
template <class Rng> world random_world(Rng& rng, const random_world_options& o = {}) {
    auto uniform = [&](double lo, double hi) {
        const double u = double(std::uint32_t(rng() & 0xffffffffu)) / 4294967296.0;
        return lo + (hi - lo) * u;
    };
    world w;
    w.bounds = o.bounds;
    while (int(w.obstacles.size()) < o.count) {
        const vec2 c{uniform(o.bounds.min.x, o.bounds.max.x), uniform(o.bounds.min.z, o.bounds.max.z)};
        const bool is_box = uniform(0, 1) < 0.5;
        obstacle ob = is_box ? obstacle::box(c, {uniform(o.min_size, o.max_size), uniform(o.min_size, o.max_size)},
                                             uniform(0, pi))
                             : obstacle::disc(c, 0.5 * uniform(o.min_size, o.max_size));
        bool clear = true;
        for (vec2 p : o.keep_clear) clear = clear && ob.distance_to(p) >= o.clear_radius;
        if (clear) w.obstacles.push_back(std::move(ob));
    }
    return w;
}

}  // namespace s2m::path
