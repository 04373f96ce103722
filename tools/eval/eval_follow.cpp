// The trajectory-following evaluation (the paper's appendix B, Table 2, on our data): three shapes,
// each followed from 50 seed poses of the test takes, scored with the spec's quality measures.
//
//   wave    x(t) = 2 sin(t), z(t) = t (advancing 1 m/s), 21 s
//   circle  diameter 5 m, one lap in 20 s, 21 s
//   square  side 5 m at 1 m/s, 21 s
//
// Seeds: with std::mt19937_64(seed), 50 (take, frame) pairs drawn uniformly from the test takes
// (both parts of the split); the seed pose is placed at the shape's start, facing along it. Only
// train-split clips of the database are searched, so no seed take is in the candidates.
//
//   s2m_eval_follow --db data/default.s2mdb --takes DIR... [--seeds 50] [--seed 0] [--json FILE] [--bvh-dir DIR]
#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/bvh_export.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/features/kinematics.hpp>
#include <s2m/io/bvh.hpp>
#include <s2m/metrics/quality.hpp>
#include <s2m/retrieve/follow.hpp>
#include <s2m/retrieve/polyline_target.hpp>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <array>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

namespace fs = std::filesystem;
using namespace s2m;

namespace {

std::vector<timed_point> shape(const std::string& name) {
    std::vector<timed_point> pts;
    const double dt = 0.05, T = 21.0;
    for (int i = 0; i * dt <= T + 1e-9; ++i) {
        const double t = i * dt;
        if (name == "wave") {
            pts.push_back({t, 2 * std::sin(t), t});
        } else if (name == "circle") {
            const double r = 2.5, w = 2 * pi_v<double> / 20.0;
            pts.push_back({t, r - r * std::cos(w * t), r * std::sin(w * t)});  // starts at 0 facing +z, turns toward +x
        } else {  // square: +z, +x, -z, -x, 5 m each at 1 m/s
            const double s = std::fmod(t, 20.0);
            const int side = int(s / 5.0);
            const double u = s - 5.0 * side;
            const double x[] = {0, u, 5, 5 - u}, z[] = {u, 5, 5 - u, 0};
            pts.push_back({t, x[side], z[side]});
        }
    }
    return pts;
}

struct seed_pose {
    std::string take;
    std::size_t frame;
    pose<double> now, before;
    std::vector<float> features;
    vec2d facing;
};

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"trajectory-following evaluation (paper appendix B)"};
    std::string db_path = "data/default.s2mdb", json_path, bvh_dir;
    std::vector<std::string> takes;
    int seeds = 50;
    std::uint64_t seed = 0;
    matching_options mo;
    app.add_option("--db", db_path);
    app.add_option("--takes", takes, "directories of Bandai BVH takes (the test takes are picked from them)")->required();
    app.add_option("--seeds", seeds);
    app.add_option("--seed", seed);
    app.add_option("--json", json_path);
    app.add_option("--bvh-dir", bvh_dir, "write each generated motion here");
    app.add_option("--top-k", mo.top_k);
    app.add_option("--interval", mo.search_interval);
    app.add_option("--contact-correction", mo.max_correction_contact);
    app.add_option("--free-correction", mo.max_correction_free);
    app.add_option("--correction-rate", mo.correction_rate);
    app.add_option("--correction-seconds", mo.correction_seconds);
    app.add_option("--halflife", mo.halflife);
    app.add_option("--margin", mo.switch_margin);
    app.add_option("--weights", mo.group_weights, "per feature group weight (lower, upper, trajectory)");
    app.add_option("--radius", mo.exclude_radius);
    std::string styles;
    app.add_option("--styles", styles, "comma-separated styles to search (default: all)");
    CLI11_PARSE(app, argc, argv);
    try {
        const motion_database db = load_database_file(db_path);
        std::vector<fs::path> test;
        for (const auto& d : takes)
            for (const auto& e : fs::recursive_directory_iterator(d))
                if (e.path().extension() == ".bvh") {
                    const auto sp = bandai::split_of(e.path().stem().string());
                    if (sp && *sp != bandai::split::train) test.push_back(e.path());
                }
        std::sort(test.begin(), test.end());
        if (test.empty()) throw error("--takes", "no test takes found");
        std::vector<std::string> style_list;
        for (std::size_t a = 0; !styles.empty() && a <= styles.size();) {
            const auto b = std::min(styles.find(',', a), styles.size());
            style_list.push_back(styles.substr(a, b - a));
            a = b + 1;
        }
        const auto candidates = locomotion_clips(db, [&](const db_clip& c) {
            const auto sp = bandai::split_of(c.name);
            if (sp && *sp != bandai::split::train) return false;
            return style_list.empty() || std::find(style_list.begin(), style_list.end(), c.labels.style) != style_list.end();
        });
        std::size_t cand_frames = 0;
        for (auto c : candidates) cand_frames += db.clips[c].frame_count;
        std::fprintf(stderr, "%zu test takes; %zu candidate clips (%zu frames)\n", test.size(), candidates.size(), cand_frames);

        // Seeds.
        std::mt19937_64 rng(seed);
        std::vector<seed_pose> seed_poses;
        const feature_layout& layout = db.layout;
        for (int i = 0; i < seeds; ++i) {
            const auto& path = test[std::uniform_int_distribution<std::size_t>(0, test.size() - 1)(rng)];
            const auto doc = bvh::read_file(path);
            if (doc.skel.size() != db.joint_count()) throw error(path.string(), "not the database's skeleton");
            clip_kinematics k;
            k.compute(doc.skel, doc.motion, db.root);
            const std::size_t n = doc.motion.frame_count();
            const std::size_t f = std::uniform_int_distribution<std::size_t>(1, n - 2)(rng);
            seed_pose s;
            s.take = path.stem().string();
            s.frame = f;
            auto copy = [&](std::size_t g, pose<double>& p) {
                const auto v = doc.motion.frame(g);
                p.rotations.assign(v.rotations.begin(), v.rotations.end());
                p.translations.assign(v.translations.begin(), v.translations.end());
            };
            copy(f, s.now);
            copy(f - 1, s.before);
            std::vector<float> take_features(k.frame_count * layout.dimension());
            db.raw_features(k, take_features);  // the learned group too, with the database's encoder
            s.features.assign(take_features.begin() + std::ptrdiff_t(f * layout.dimension()),
                              take_features.begin() + std::ptrdiff_t((f + 1) * layout.dimension()));
            db.normalizer.apply_in_place(s.features);
            seed_poses.push_back(std::move(s));
        }

        const quality_joints qj = quality_joints::for_skeleton(db.skel);
        motion_matcher mm(db, mo);
        mm.set_candidates(candidates);
        nlohmann::json report = nlohmann::json::object();
        std::printf("| shape | trajectory error / m | physics error / m | foot skating | max joint jump / m | ms per s of motion | jumps per s |\n");
        std::printf("|---|---|---|---|---|---|---|\n");
        for (const std::string name : {"wave", "circle", "square"}) {
            const polyline_target target(shape(name));
            motion_quality sum;
            double worst_jump = 0, worst_skate = 0, ms = 0;
            std::size_t jumps = 0;
            for (std::size_t i = 0; i < seed_poses.size(); ++i) {
                const auto& s = seed_poses[i];
                // Place the seed's character frame at the start, facing along the shape.
                mm.reseed(seed + i);
                const auto start = target(0.0);
                mm.start_from_pose(pose_view<double>(s.now), pose_view<double>(s.before), s.features,
                                   character_frame<double>{start.position, start.facing});
                const auto t0 = std::chrono::steady_clock::now();
                std::vector<matched_frame> info;
                const clip motion = follow(mm, target, 21.0, &info);
                for (const auto& m : info) jumps += m.jumped;
                ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
                const auto pos = global_positions(db.skel, motion);
                std::vector<vec2d> desired(motion.frame_count());
                for (std::size_t f = 0; f < desired.size(); ++f) desired[f] = target.position(double(f) * motion.frame_time);
                const auto q = measure_quality<double>(pos, db.joint_count(), motion.frame_time, qj, desired);
                sum.trajectory_error += q.trajectory_error;
                sum.physics_error += q.physics_error;
                sum.foot_skating += q.foot_skating;
                worst_jump = std::max(worst_jump, q.joint_jump);
                worst_skate = std::max(worst_skate, q.foot_skating);
                if (!bvh_dir.empty()) {
                    fs::create_directories(bvh_dir);
                    bvh::write_file(fs::path(bvh_dir) / (name + "_" + std::to_string(i) + ".bvh"), to_bvh_document(db, motion));
                }
            }
            const double n = double(seed_poses.size());
            std::printf("| %s | %.3f | %.4f | %.4f (worst %.4f) | %.3f | %.2f | %.2f |\n", name.c_str(), sum.trajectory_error / n,
                        sum.physics_error / n, sum.foot_skating / n, worst_skate, worst_jump, ms / n / 21.0, double(jumps) / n / 21.0);
            report[name] = {{"trajectory_error", sum.trajectory_error / n}, {"physics_error", sum.physics_error / n},
                            {"foot_skating", sum.foot_skating / n}, {"foot_skating_worst", worst_skate},
                            {"joint_jump_max", worst_jump}, {"ms_per_second", ms / n / 21.0}};
        }
        if (!json_path.empty()) std::ofstream(json_path) << report.dump(2) << "\n";
    } catch (const s2m::error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
    return 0;
}
