// The matching benchmark's real data (issue 3): the searched set is every non-test Bandai take of
// ds1 + ds2, as normalised database features; the queries are 1,000 random frames of test takes,
// each frame's pose features (lower and upper body) combined with the trajectory features of
// another random test frame, which is what a controller asks for. Frames whose clip ends within
// the trajectory horizon are excluded from the answers.
#pragma once

#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_builder.hpp>
#include <s2m/io/bvh.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <random>
#include <vector>

namespace s2m::bench {

struct real_match_set {
    std::size_t n = 0, dim = 0, queries = 0;
    std::vector<float> points;          // n x dim, normalised (weights already applied)
    std::vector<float> query_points;    // queries x dim
    std::vector<std::uint8_t> excluded; // n: 1 where the clip ends within the horizon
    double parse_and_features_s = 0;    // parse + kinematics + features of the searched set
    std::size_t takes = 0;
};

inline std::filesystem::path bandai_dir(const std::filesystem::path& unpack, int n) {
    return unpack / ("ds" + std::to_string(n)) / "dataset" / ("Bandai-Namco-Research-Motiondataset-" + std::to_string(n)) / "data";
}

/// Empty when the unpacked takes are not there.
inline real_match_set load_real_match_set(const std::filesystem::path& unpack, std::size_t query_count = 1000,
                                          std::uint32_t seed = 1) {
    real_match_set out;
    std::vector<std::filesystem::path> train, test;
    for (int n : {1, 2}) {
        std::error_code ec;
        const auto dir = bandai_dir(unpack, n);
        if (!std::filesystem::is_directory(dir, ec)) return out;
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
            if (e.path().extension() != ".bvh") continue;
            const auto split = bandai::split_of(e.path().stem().string());
            (split == bandai::split::train ? train : test).push_back(e.path());
        }
    }
    std::sort(train.begin(), train.end());
    std::sort(test.begin(), test.end());

    const auto t0 = std::chrono::steady_clock::now();
    database_builder b;
    for (const auto& t : train) b.add(bvh::read_file(t), *bandai::labels_from_name(t.stem().string()), t.string());
    const motion_database db = b.finish();
    out.parse_and_features_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out.takes = train.size();
    out.n = db.frame_count();
    out.dim = db.feature_dimension();
    out.points = db.normalized;
    out.excluded.assign(out.n, 0);
    const std::uint32_t horizon = db.layout.horizon();
    for (const auto& c : db.clips)
        for (std::uint32_t f = c.frame_count > horizon ? c.frame_count - horizon : 0; f < c.frame_count; ++f)
            out.excluded[c.first_frame + f] = 1;

    // Test frames' features, normalised like the searched set.
    std::vector<float> test_rows;
    clip_kinematics k;
    const layout_extractor extract{&db.layout};
    std::vector<float> row(out.dim);
    for (const auto& t : test) {
        const auto d = bvh::read_file(t);
        k.compute(d.skel, d.motion, db.root);
        for (std::size_t f = 0; f + horizon < d.motion.frame_count(); ++f) {
            extract.extract(k, f, row);
            db.normalizer.apply_in_place(row);
            test_rows.insert(test_rows.end(), row.begin(), row.end());
        }
    }
    const std::size_t test_frames = test_rows.size() / out.dim;
    const std::size_t pose_dims = db.layout.offset(2);  // lower + upper body; the trajectory follows
    std::mt19937 rng(seed);
    std::uniform_int_distribution<std::size_t> pick(0, test_frames - 1);
    out.queries = query_count;
    out.query_points.resize(query_count * out.dim);
    for (std::size_t q = 0; q < query_count; ++q) {
        const std::size_t a = pick(rng), b2 = pick(rng);
        std::copy_n(&test_rows[a * out.dim], pose_dims, &out.query_points[q * out.dim]);
        std::copy_n(&test_rows[b2 * out.dim + pose_dims], out.dim - pose_dims, &out.query_points[q * out.dim + pose_dims]);
    }
    return out;
}

}  // namespace s2m::bench
