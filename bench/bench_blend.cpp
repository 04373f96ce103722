// One in-betweening transition on a real take (the built-in database's first clip of 200 frames or more, frames
// 100-129 replaced: 10 context frames before, the target after), the way `s2m inbetween` makes it:
// the transition network (data/pmt.safetensors, 3 passes, our kernels, one thread) against the
// weightless baselines in the same binary, SLERP and inertialisation (blend/inbetween.hpp). Also 15
// frames, the pipeline's transition length. Times include building the network's input and decoding
// its output.
#include <s2m/blend/inbetween.hpp>
#include <s2m/blend/pmt_transition.hpp>
#include <s2m/db/database_file.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>
#include <string>

namespace {

const s2m::motion_database& database() {
    static const s2m::motion_database db = s2m::load_database_file(std::filesystem::path(S2M_SOURCE_DIR) / "data" / "default.s2mdb");
    return db;
}

/// A take to cut into: the first clip with at least 200 frames.
s2m::clip take() {
    const auto& db = database();
    for (std::size_t c = 0; c < db.clips.size(); ++c)
        if (db.clips[c].frame_count >= 200) return db.clip_motion(c);
    throw s2m::error("bench_blend", "no clip of 200 frames");
}

void bm_network(benchmark::State& state) {
    const auto length = std::size_t(state.range(0));
    s2m::pmt_transition net(s2m::nn::safetensors::load(std::filesystem::path(S2M_SOURCE_DIR) / "data" / "pmt.safetensors"),
                            database().skel);
    const s2m::clip base = take();
    s2m::clip c = base;
    for (auto _ : state) {
        s2m::inbetween(c, 100, length, net);
        benchmark::DoNotOptimize(c.rotations.data());
    }
}

void bm_baseline(benchmark::State& state, s2m::inbetween_method m) {
    const auto length = std::size_t(state.range(0));
    s2m::clip c = take();
    for (auto _ : state) {
        s2m::inbetween(c, 100, length, m);
        benchmark::DoNotOptimize(c.rotations.data());
    }
}

}  // namespace

BENCHMARK(bm_network)->Name("inbetween/pmt")->Arg(15)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_baseline, slerp, s2m::inbetween_method::slerp)->Name("inbetween/slerp")->Arg(15)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(bm_baseline, inertial, s2m::inbetween_method::inertial)->Name("inbetween/inertial")->Arg(15)->Arg(30)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
