// Database building and loading.
//
//   BM_BuildDatabase_FullSet   parse every non-test Bandai take of ds1 + ds2 (the split of the data
//                              README) and build the database: contacts and features of every frame
//   BM_LoadDefaultDatabase     load data/default.s2mdb (decode, recompute contacts and features)
//
// The takes are read from the folders the tests unpack (build/data/ds1, build/data/ds2).
#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_builder.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/io/bvh.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

namespace {

std::vector<std::filesystem::path> non_test_takes() {
    std::vector<std::filesystem::path> out;
    for (int n : {1, 2}) {
        const auto dir = std::filesystem::path(S2M_UNPACK_DIR) / ("ds" + std::to_string(n)) / "dataset" /
                         ("Bandai-Namco-Research-Motiondataset-" + std::to_string(n)) / "data";
        std::error_code ec;
        if (!std::filesystem::is_directory(dir, ec)) {
            std::fprintf(stderr, "bench_db: %s missing (run the tests once to unpack the Bandai data)\n", dir.c_str());
            std::exit(2);
        }
        for (const auto& e : std::filesystem::directory_iterator(dir))
            if (e.path().extension() == ".bvh" && s2m::bandai::split_of(e.path().stem().string()) == s2m::bandai::split::train)
                out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

void BM_BuildDatabase_FullSet(benchmark::State& state) {
    const auto takes = non_test_takes();
    std::size_t frames = 0;
    for (auto _ : state) {
        s2m::database_builder b;
        for (const auto& t : takes)
            b.add(s2m::bvh::read_file(t), *s2m::bandai::labels_from_name(t.stem().string()), t.string());
        const auto db = b.finish();
        frames = db.frame_count();
        benchmark::DoNotOptimize(db.normalized.data());
    }
    state.counters["takes"] = double(takes.size());
    state.counters["frames"] = double(frames);
}
BENCHMARK(BM_BuildDatabase_FullSet)->Unit(benchmark::kSecond)->Iterations(1);

void BM_LoadDefaultDatabase(benchmark::State& state) {
    const auto path = std::filesystem::path(S2M_SOURCE_DIR) / "data" / "default.s2mdb";
    std::size_t frames = 0;
    for (auto _ : state) {
        const auto db = s2m::load_database_file(path);
        frames = db.frame_count();
        benchmark::DoNotOptimize(db.normalized.data());
    }
    state.counters["frames"] = double(frames);
}
BENCHMARK(BM_LoadDefaultDatabase)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
