// Path finding: the one-time preparation of a scene (the tangent graph) and path queries on it,
// radius 0.3 m, on one thread.
//
//   BM_PathPrepare_Default     s2m::path::planner built from the default scene (17 obstacles)
//   BM_PathQuery_Default       queries between every ordered pair of the default scene's locations
//   BM_PathPrepare_Dense       the dense scene: 50 x 50 m, 200 random boxes and discs of 0.5 to 2 m
//                              (s2m::path::random_world, std::mt19937 seed 0), kept 1 m from the corners
//   BM_PathQuery_DenseCorners  one query across it, (-23, -23) to (23, 23)
//   BM_PathQuery_DenseRandom   64 random pairs of free points that are connected (seed 1), in turn
//
// Each query is timed on its own too: the counters p50_ms (the median per query) and max_ms.
// The goal: a dense-scene query under 2 ms median.
#include <s2m/io/scene.hpp>
#include <s2m/path/planner.hpp>
#include <s2m/path/random_world.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

namespace {

using s2m::path::vec2;
constexpr double radius = 0.3;

const s2m::path::world& default_world() {
    static const s2m::path::world w = s2m::default_scene().to_world();
    return w;
}

const s2m::path::world& dense_world() {
    static const s2m::path::world w = [] {
        std::mt19937 rng(0);
        s2m::path::random_world_options o;  // 50 x 50 m, 200 obstacles of 0.5 to 2 m
        o.keep_clear = {{-23, -23}, {23, 23}};
        return s2m::path::random_world(rng, o);
    }();
    return w;
}

struct query {
    vec2 from, to;
};

void run_queries(benchmark::State& state, const s2m::path::world& w, const std::vector<query>& queries) {
    const s2m::path::planner p(w, radius);
    s2m::path::planner::workspace ws;
    for (const auto& q : queries)  // every query must find a path, and warms the workspace
        if (!p.find(q.from, q.to, ws).found()) {
            std::fprintf(stderr, "bench_path: no path from (%g, %g) to (%g, %g)\n", q.from.x, q.from.z, q.to.x, q.to.z);
            std::exit(1);
        }
    std::vector<double> ms;
    std::size_t i = 0;
    for (auto _ : state) {
        const auto& q = queries[i++ % queries.size()];
        const auto t0 = std::chrono::steady_clock::now();
        auto r = p.find(q.from, q.to, ws);
        benchmark::DoNotOptimize(r.path.length());
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    state.counters["p50_ms"] = ms[ms.size() / 2];
    state.counters["max_ms"] = ms.back();
    state.counters["nodes"] = double(p.node_count());
}

void prepare(benchmark::State& state, const s2m::path::world& w) {
    std::size_t nodes = 0;
    for (auto _ : state) {
        const s2m::path::planner p(w, radius);
        nodes = p.node_count();
        benchmark::DoNotOptimize(nodes);
    }
    state.counters["nodes"] = double(nodes);
    state.counters["obstacles"] = double(w.obstacles.size());
}

void BM_PathPrepare_Default(benchmark::State& state) { prepare(state, default_world()); }
BENCHMARK(BM_PathPrepare_Default)->Unit(benchmark::kMillisecond);

void BM_PathQuery_Default(benchmark::State& state) {
    const auto s = s2m::default_scene();
    std::vector<query> q;
    for (const auto& a : s.locations)
        for (const auto& b : s.locations)
            if (&a != &b) q.push_back({a.position, b.position});
    run_queries(state, default_world(), q);
}
BENCHMARK(BM_PathQuery_Default)->Unit(benchmark::kMillisecond);

void BM_PathPrepare_Dense(benchmark::State& state) { prepare(state, dense_world()); }
BENCHMARK(BM_PathPrepare_Dense)->Unit(benchmark::kMillisecond);

void BM_PathQuery_DenseCorners(benchmark::State& state) {
    run_queries(state, dense_world(), {{{-23, -23}, {23, 23}}});
}
BENCHMARK(BM_PathQuery_DenseCorners)->Unit(benchmark::kMillisecond);

void BM_PathQuery_DenseRandom(benchmark::State& state) {
    const s2m::path::planner p(dense_world(), radius);
    std::mt19937 rng(1);
    auto coord = [&] { return -25.0 + 50.0 * (double(rng()) / 4294967296.0); };
    std::vector<query> q;
    while (q.size() < 64) {
        const vec2 a{coord(), coord()}, b{coord(), coord()};
        if (!p.is_free(a) || !p.is_free(b) || !p.find(a, b).found()) continue;
        q.push_back({a, b});
    }
    run_queries(state, dense_world(), q);
}
BENCHMARK(BM_PathQuery_DenseRandom)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
