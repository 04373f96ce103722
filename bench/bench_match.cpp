// Exact 1-nearest-neighbour queries over the motion-matching set of issue 3: our brute-force scan (the
// baseline), our generic KD-tree, our fastest exact index (box_tree) and nanoflann, on the same points
// and weights; the time to build each index; and parse + features + index of the whole set from BVH.
//
// The searched set is every non-test take of Bandai ds1 + ds2 (the split of the data README), as the
// database's normalised features (z-score x group weight, default layout: 45 dimensions), read from
// the folders the tests unpack (build/data/ds1, ds2). Queries: 1,000 random frames of test takes, each
// one's pose features with the trajectory features of another random test frame (what a controller asks
// for; match_real_data.hpp). One query per iteration, cycling through the 1,000. Before timing, every
// index answers all queries once and is compared with brute force: `mismatches` counts differing
// nearest indices (0 expected: all are exact). The *_Excluding variants skip the frames whose clip ends
// within the trajectory horizon, as the matcher does.
//
// S2M_BENCH_SYNTHETIC=1 uses match_data.hpp's synthetic motion-like set instead (N = S2M_BENCH_N,
// default 380,000; D = S2M_BENCH_D, default 45). Run with --benchmark_min_time=0.1 (a plain number in
// Google Benchmark 1.7).
#include <s2m/match/box_tree.hpp>
#include <s2m/match/brute_force.hpp>
#include <s2m/match/kdtree.hpp>

#include "match_data.hpp"
#include "match_real_data.hpp"

#include <benchmark/benchmark.h>
#include <nanoflann.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace {

using namespace s2m;

std::size_t env_size(const char* name, std::size_t fallback) {
    const char* v = std::getenv(name);
    if (!v || !*v) return fallback;
    const long long n = std::atoll(v);
    return n > 0 ? static_cast<std::size_t>(n) : fallback;
}

constexpr std::size_t query_count = 1000;

struct match_set {
    bench::point_set set;                 // the searched points
    bench::point_set queries;
    std::vector<float> weights;           // per dimension
    std::vector<std::uint8_t> excluded;   // per point: 1 = never an answer (clip ends); may be empty
    std::size_t takes = 0;
};

const match_set& data() {
    static const match_set s = [] {
        match_set out;
        if (env_size("S2M_BENCH_SYNTHETIC", 0)) {
            const std::size_t n = env_size("S2M_BENCH_N", 380000), d = env_size("S2M_BENCH_D", 45);
            auto syn = bench::synthetic_motion(n, query_count, d, 1);
            out.set = std::move(syn.set);
            out.queries = std::move(syn.queries);
            out.weights = std::move(syn.weights);
            std::fprintf(stderr, "bench_match: synthetic motion features, N = %zu points, D = %zu, %zu queries\n",
                         out.set.size(), out.set.dim, out.queries.size());
            return out;
        }
        auto real = bench::load_real_match_set(S2M_UNPACK_DIR, query_count);
        if (real.n == 0) {
            std::fprintf(stderr, "bench_match: the Bandai takes are not unpacked in %s (run the tests once), or "
                                 "set S2M_BENCH_SYNTHETIC=1\n", S2M_UNPACK_DIR);
            std::exit(2);
        }
        out.set.dim = out.queries.dim = real.dim;
        out.set.points = std::move(real.points);
        out.queries.points = std::move(real.query_points);
        out.weights.assign(real.dim, 1.0f);   // the group weights are already in the normalised features
        out.excluded = std::move(real.excluded);
        out.takes = real.takes;
        std::size_t excluded = 0;
        for (auto e : out.excluded) excluded += e;
        std::fprintf(stderr,
                     "bench_match: Bandai ds1 + ds2 non-test takes: %zu takes, N = %zu frames, D = %zu features, "
                     "%zu excluded clip-end frames; %zu queries from test takes\n",
                     out.takes, out.set.size(), out.set.dim, excluded, out.queries.size());
        return out;
    }();
    return s;
}

struct clip_end_exclusion {
    const std::uint8_t* excluded;
    bool operator()(std::uint32_t i) const noexcept { return excluded[i] != 0; }
};
clip_end_exclusion clip_ends() { return {data().excluded.data()}; }

match::dense_points<> points() { return {data().set.points, data().set.dim}; }
std::span<const float> query(std::size_t i) { return {data().queries.row(i), data().queries.dim}; }

void set_counters(benchmark::State& state) {
    state.counters["N"] = static_cast<double>(data().set.size());
    state.counters["D"] = static_cast<double>(data().set.dim);
}

const match::brute_force<>& brute_force() {
    static const match::brute_force<> bf(points(), data().weights);
    return bf;
}

/// The brute-force nearest index of every query (computed once per predicate).
const std::vector<std::uint32_t>& reference(bool excluding) {
    static std::vector<std::uint32_t> ref[2];
    auto& out = ref[excluding];
    if (out.empty()) {
        out.resize(query_count);
        match::knn_result r;
        for (std::size_t i = 0; i < query_count; ++i) {
            if (excluding) brute_force().knn(query(i), 1, r, clip_ends());
            else brute_force().knn(query(i), 1, r);
            out[i] = r[0].index;
        }
    }
    return out;
}

template <class Nearest> double mismatches(Nearest&& nearest, bool excluding = false) {
    std::size_t bad = 0;
    for (std::size_t i = 0; i < query_count; ++i) bad += nearest(i) != reference(excluding)[i];
    return static_cast<double>(bad);
}

bool can_exclude(benchmark::State& state) {
    if (!data().excluded.empty()) return true;
    state.SkipWithError("no clip ends in the synthetic set");
    return false;
}

// --- nanoflann, over the points scaled by sqrt(w): exact for weighted L2 ----------------------------

struct nanoflann_points {
    std::vector<float> values;   // N x D, scaled
    std::size_t n = 0, dim = 0;
    std::size_t kdtree_get_point_count() const { return n; }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return values[i * dim + d]; }
    template <class Box> bool kdtree_get_bbox(Box&) const { return false; }
};
// L2_Adaptor (not L2_Simple_Adaptor): it abandons a distance past the worst, nanoflann's choice for
// high dimensions, and was the faster of the two here.
using nanoflann_tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Adaptor<float, nanoflann_points>,
                                                           nanoflann_points, -1, std::uint32_t>;
constexpr std::size_t nanoflann_leaf = 16;   // of 10, 16 and 32 the fastest here

const nanoflann_points& nanoflann_data() {
    static const nanoflann_points p = [] {
        nanoflann_points out;
        out.n = data().set.size();
        out.dim = data().set.dim;
        out.values = data().set.points;
        for (std::size_t i = 0; i < out.n; ++i)
            for (std::size_t d = 0; d < out.dim; ++d) out.values[i * out.dim + d] *= std::sqrt(data().weights[d]);
        return out;
    }();
    return p;
}

std::uint32_t nanoflann_nearest(const nanoflann_tree& tree, std::span<const float> q, std::vector<float>& scaled) {
    for (std::size_t d = 0; d < q.size(); ++d) scaled[d] = q[d] * std::sqrt(data().weights[d]);
    std::uint32_t index = 0;
    float distance2 = 0.0f;
    nanoflann::KNNResultSet<float, std::uint32_t> result(1);
    result.init(&index, &distance2);
    tree.findNeighbors(result, scaled.data(), nanoflann::SearchParams());
    return index;
}

// --- Queries ------------------------------------------------------------------------------------------

template <class Index, class Excluded>
void time_queries(benchmark::State& state, const Index& index, Excluded excluded) {
    match::knn_result r;
    index.prepare(r, 1);
    std::size_t i = 0;
    for (auto _ : state) {
        index.knn(query(i), 1, r, excluded);
        benchmark::DoNotOptimize(r[0]);
        i = (i + 1) % query_count;
    }
    set_counters(state);
}

const match::kdtree<>& kdtree() {
    static const match::kdtree<> tree(points(), data().weights);
    return tree;
}
const match::box_tree<>& box_tree() {
    static const match::box_tree<> tree(points(), data().weights);
    return tree;
}

void BM_Match_BruteForce(benchmark::State& state) { time_queries(state, brute_force(), match::no_exclusion{}); }

void BM_Match_KdTree(benchmark::State& state) {
    match::knn_result r;
    state.counters["mismatches"] = mismatches([&](std::size_t q) {
        kdtree().knn(query(q), 1, r);
        return r[0].index;
    });
    time_queries(state, kdtree(), match::no_exclusion{});
}

void BM_Match_Accelerated(benchmark::State& state) {
    match::knn_result r;
    match::box_tree<>::query_stats stats;
    state.counters["mismatches"] = mismatches([&](std::size_t q) {
        box_tree().knn(query(q), 1, r, match::no_exclusion{}, &stats);
        return r[0].index;
    });
    // What a query looks at, on average: tree nodes opened, leaves (8 points each) measured.
    state.counters["nodes"] = static_cast<double>(stats.nodes) / query_count;
    state.counters["leaves"] = static_cast<double>(stats.leaves) / query_count;
    time_queries(state, box_tree(), match::no_exclusion{});
}

void BM_Match_Nanoflann(benchmark::State& state) {
    static const nanoflann_tree tree(static_cast<int>(data().set.dim), nanoflann_data(),
                                     nanoflann::KDTreeSingleIndexAdaptorParams(nanoflann_leaf));
    std::vector<float> scaled(data().set.dim);
    state.counters["mismatches"] = mismatches([&](std::size_t q) { return nanoflann_nearest(tree, query(q), scaled); });
    std::size_t i = 0;
    for (auto _ : state) {
        benchmark::DoNotOptimize(nanoflann_nearest(tree, query(i), scaled));
        i = (i + 1) % query_count;
    }
    set_counters(state);
}

void BM_Match_BruteForce_Excluding(benchmark::State& state) {
    if (can_exclude(state)) time_queries(state, brute_force(), clip_ends());
}

void BM_Match_Accelerated_Excluding(benchmark::State& state) {
    if (!can_exclude(state)) return;
    match::knn_result r;
    state.counters["mismatches"] = mismatches(
        [&](std::size_t q) {
            box_tree().knn(query(q), 1, r, clip_ends());
            return r[0].index;
        },
        true);
    time_queries(state, box_tree(), clip_ends());
}

// --- Builds -------------------------------------------------------------------------------------------

void BM_Build_KdTree(benchmark::State& state) {
    for (auto _ : state) {
        match::kdtree<> tree(points(), data().weights);
        benchmark::DoNotOptimize(tree.node_count());
    }
    set_counters(state);
}

void BM_Build_Accelerated(benchmark::State& state) {
    for (auto _ : state) {
        match::box_tree<> tree(points(), data().weights);
        benchmark::DoNotOptimize(tree.node_count());
        state.counters["MB"] = static_cast<double>(tree.memory_bytes()) / 1e6;
    }
    set_counters(state);
}

void BM_Build_Nanoflann(benchmark::State& state) {
    const auto& pts = nanoflann_data();   // the scaled copy is made once, outside the timing
    for (auto _ : state) {
        nanoflann_tree tree(static_cast<int>(pts.dim), pts, nanoflann::KDTreeSingleIndexAdaptorParams(nanoflann_leaf));
        benchmark::DoNotOptimize(&tree);
    }
    set_counters(state);
}

/// From unpacked BVH files to a searchable index: parse every non-test take, compute kinematics,
/// contacts and features (database_builder), and build the box tree over the normalised features.
void BM_Build_FullSet_FromBvh(benchmark::State& state) {
    std::vector<std::filesystem::path> takes;
    for (int n : {1, 2}) {
        std::error_code ec;
        const auto dir = bench::bandai_dir(S2M_UNPACK_DIR, n);
        if (!std::filesystem::is_directory(dir, ec)) {
            state.SkipWithError("the Bandai takes are not unpacked");
            return;
        }
        for (const auto& e : std::filesystem::directory_iterator(dir))
            if (e.path().extension() == ".bvh" && bandai::split_of(e.path().stem().string()) == bandai::split::train)
                takes.push_back(e.path());
    }
    std::sort(takes.begin(), takes.end());
    double features_s = 0, index_s = 0;
    std::size_t frames = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        database_builder b;
        for (const auto& t : takes) b.add(bvh::read_file(t), *bandai::labels_from_name(t.stem().string()), t.string());
        const motion_database db = b.finish();
        const auto t1 = std::chrono::steady_clock::now();
        const match::box_tree<> tree(match::dense_points<>(db.normalized, db.feature_dimension()));
        const auto t2 = std::chrono::steady_clock::now();
        benchmark::DoNotOptimize(tree.node_count());
        frames = db.frame_count();
        features_s = std::chrono::duration<double>(t1 - t0).count();
        index_s = std::chrono::duration<double>(t2 - t1).count();
    }
    state.counters["takes"] = static_cast<double>(takes.size());
    state.counters["N"] = static_cast<double>(frames);
    state.counters["parse_features_s"] = features_s;
    state.counters["index_s"] = index_s;
}

}  // namespace

BENCHMARK(BM_Match_BruteForce)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Match_KdTree)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Match_Accelerated)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Match_Nanoflann)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Match_BruteForce_Excluding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Match_Accelerated_Excluding)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Build_KdTree)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build_Accelerated)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build_Nanoflann)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Build_FullSet_FromBvh)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
