// BVH parse throughput on dataset-1_dance-short_normal_001.bvh (2.4 MB, 1901 frames x 132 values).
//
//   BM_BvhRead_Memory          s2m::bvh::read on text already in memory (parse + Euler -> quaternions)
//   BM_BvhRead_File            s2m::bvh::read_file: the file read included
//   BM_BvhRead_IostreamPeer    a peer in the same run: getline + istringstream >> double into a
//                              channel matrix, the idiom of small BVH readers (no conversion at all)
//   BM_BvhWrite                s2m::bvh::write of the same take
//
// The take is found in the ds1 folder the tests unpack (build/data/ds1) or at $S2M_BENCH_BVH.
#include <s2m/io/bvh.hpp>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::filesystem::path take_path() {
    if (const char* p = std::getenv("S2M_BENCH_BVH")) return p;
    return std::filesystem::path(S2M_UNPACK_DIR) / "ds1/dataset/Bandai-Namco-Research-Motiondataset-1/data" /
           "dataset-1_dance-short_normal_001.bvh";
}

const std::string& take_text() {
    static const std::string text = [] {
        try {
            return s2m::io::read_file(take_path());
        } catch (const s2m::error& e) {
            std::fprintf(stderr, "bench_bvh: %s (run the tests once to unpack ds1, or set S2M_BENCH_BVH)\n", e.what());
            std::exit(2);
        }
    }();
    return text;
}

void BM_BvhRead_Memory(benchmark::State& state) {
    const std::string& text = take_text();
    for (auto _ : state) {
        auto d = s2m::bvh::read(text, "take.bvh");
        benchmark::DoNotOptimize(d.motion.rotations.data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}
BENCHMARK(BM_BvhRead_Memory)->Unit(benchmark::kMillisecond);

void BM_BvhRead_File(benchmark::State& state) {
    const auto path = take_path();
    (void)take_text();
    for (auto _ : state) {
        auto d = s2m::bvh::read_file(path);
        benchmark::DoNotOptimize(d.motion.rotations.data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(take_text().size()));
}
BENCHMARK(BM_BvhRead_File)->Unit(benchmark::kMillisecond);

// The peer: tokenises with iostreams and stores raw channel values only (no rotations built), so
// it does strictly less work than s2m::bvh::read.
void BM_BvhRead_IostreamPeer(benchmark::State& state) {
    const std::string& text = take_text();
    for (auto _ : state) {
        std::istringstream in(text);
        std::string line;
        std::size_t channels = 0;
        while (std::getline(in, line)) {
            std::istringstream words(line);
            std::string w;
            words >> w;
            if (w == "CHANNELS") {
                std::size_t n = 0;
                words >> n;
                channels += n;
            } else if (w == "MOTION") {
                break;
            }
        }
        std::size_t frames = 0;
        std::getline(in, line);
        std::istringstream(line.substr(line.find(':') + 1)) >> frames;
        std::getline(in, line);  // Frame Time
        std::vector<double> values(frames * channels);
        for (std::size_t f = 0; f < frames && std::getline(in, line); ++f) {
            std::istringstream row(line);
            for (std::size_t c = 0; c < channels; ++c) row >> values[f * channels + c];
        }
        benchmark::DoNotOptimize(values.data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(text.size()));
}
BENCHMARK(BM_BvhRead_IostreamPeer)->Unit(benchmark::kMillisecond);

void BM_BvhWrite(benchmark::State& state) {
    const auto d = s2m::bvh::read(take_text(), "take.bvh");
    std::size_t bytes = 0;
    for (auto _ : state) {
        std::string out = s2m::bvh::write(d);
        bytes = out.size();
        benchmark::DoNotOptimize(out.data());
    }
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
}
BENCHMARK(BM_BvhWrite)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
