// s2m follow --trajectory FILE [--text TEXT] [--db FILE] [--seed N] [--start CLIP:FRAME] --out FILE.bvh
//            [--report FILE.json]
// Follows position-time pairs ({"points": [[t, x, z], ...]}) with motion matching over the
// database's forward-locomotion clips (walk, walk turns, run, dash): the trajectory features pick
// walking, running or dashing frames by the target's speed. --text narrows the candidates to the
// locomotion clips the text matches best (its manner and style: "jog happily", "a tired old man").
// The report lists the segments (which clip and frame each range of output frames came from), the
// planned trajectory per frame, the spec's quality measures and warnings.
#include "commands.hpp"
#include "data_files.hpp"
#include "follow_text.hpp"

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/bvh_export.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/io/bvh_writer.hpp>
#include <s2m/io/file.hpp>
#include <s2m/io/trajectory.hpp>
#include <s2m/metrics/quality.hpp>
#include <s2m/retrieve/follow.hpp>
#include <s2m/retrieve/polyline_target.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <memory>
#include <string>

namespace s2m::cli {

namespace {

/// "CLIP:FRAME": a clip name (or index) of the database and a frame of it.
std::uint32_t parse_start(const motion_database& db, const std::string& s) {
    const auto colon = s.rfind(':');
    if (colon == std::string::npos) throw s2m::error("--start", "expected CLIP:FRAME, found '" + s + "'");
    const std::string name = s.substr(0, colon);
    double frame = 0;
    if (!parse_number(s.substr(colon + 1), frame) || frame < 0 || frame != std::floor(frame))
        throw s2m::error("--start", "the frame must be a whole number >= 0, found '" + s.substr(colon + 1) + "'");
    for (std::size_t c = 0; c < db.clips.size(); ++c) {
        double index = -1;
        if (db.clips[c].name == name || (parse_number(name, index) && index == double(c))) {
            if (frame >= db.clips[c].frame_count)
                throw s2m::error("--start", "clip '" + db.clips[c].name + "' has " + std::to_string(db.clips[c].frame_count) +
                                                " frames, frame " + s.substr(colon + 1) + " asked for");
            return db.clips[c].first_frame + std::uint32_t(frame);
        }
    }
    throw s2m::error("--start", "no clip '" + name + "' in the database");
}
}  // namespace

registered add_follow(CLI::App& app) {
    auto* cmd = app.add_subcommand("follow", "follow a trajectory of [t, x, z] points with motion matching (BVH out)");
    struct options {
        std::string trajectory, text, db, start, out, report;
        std::uint64_t seed = 0;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--trajectory", o->trajectory, "trajectory file (JSON {\"points\": [[t, x, z], ...]}), or - for standard input")->required();
    cmd->add_option("--text", o->text, "how to move (\"jog happily\"): narrows the locomotion clips by text");
    cmd->add_option("--db", o->db, "motion database (.s2mdb); default: the built-in one");
    cmd->add_option("--seed", o->seed, "seed of the random choice among the best matches")->default_val(0);
    cmd->add_option("--start", o->start, "start from this database frame's pose (CLIP:FRAME, clip name or index)");
    cmd->add_option("--out", o->out, "output BVH file")->required();
    cmd->add_option("--report", o->report, "report file (JSON)");
    return {cmd, [o]() {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string name = o->trajectory == "-" ? "<stdin>" : o->trajectory;
        const trajectory_file traj = parse_trajectory(read_input(o->trajectory), name);
        const motion_database db = load_database_file(o->db.empty() ? data_file("default.s2mdb") : std::filesystem::path(o->db));
        std::vector<std::string> warnings;
        std::vector<std::uint32_t> candidates = locomotion_clips(db);
        if (candidates.empty()) throw s2m::error(o->db.empty() ? "default.s2mdb" : o->db, "the database has no forward-locomotion clips (walk, run, dash)");
        std::vector<std::uint32_t> preferred;
        if (!o->text.empty()) {
            auto choice = narrow_by_text(db, o->text, warnings);
            candidates = std::move(choice.clips);
            preferred = std::move(choice.preferred);
        }

        const polyline_target target(traj.points);
        matching_options mo;
        mo.seed = o->seed;
        motion_matcher mm(db, mo);
        mm.set_candidates(candidates, preferred);
        const target_sample start = target(0.0);
        const std::uint32_t first = o->start.empty() ? resting_frame(db, candidates) : parse_start(db, o->start);
        mm.start(first, character_frame<double>{start.position, start.facing});
        std::vector<matched_frame> frames;
        clip motion = follow(mm, target, traj.duration(), &frames);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

        const std::filesystem::path out(o->out);
        io::write_file_atomic(out, bvh::write(to_bvh_document(db, motion)));
        if (o->report.empty()) return 0;

        nlohmann::ordered_json j;
        const double fps = 1.0 / motion.frame_time;
        j["fps"] = std::round(fps * 1e4) / 1e4;
        j["frame_count"] = motion.frame_count();
        j["seed"] = o->seed;
        j["blend"] = mo.inertialize ? "inertial" : "none";
        j["segments"] = nlohmann::ordered_json::array();
        for (std::size_t f = 0; f < frames.size();) {
            std::size_t e = f + 1;
            while (e < frames.size() && !frames[e].jumped && frames[e].clip == frames[f].clip) ++e;
            const auto& c = db.clips[frames[f].clip];
            nlohmann::ordered_json s;
            s["start_frame"] = f;
            s["end_frame"] = e;
            s["source"] = "retrieved";
            s["clip"] = c.name;
            s["content"] = c.labels.content;
            s["style"] = c.labels.style;
            s["clip_frame"] = frames[f].clip_frame;
            s["transition"] = frames[f].jumped ? "inertial" : "none";
            j["segments"].push_back(std::move(s));
            f = e;
        }
        std::vector<vec2d> desired(motion.frame_count());
        j["planned_trajectory"] = nlohmann::ordered_json::array();
        for (std::size_t f = 0; f < desired.size(); ++f) {
            desired[f] = target.position(double(f) * motion.frame_time);
            j["planned_trajectory"].push_back({round4(desired[f].x()), round4(desired[f].y())});
        }
        const auto pos = global_positions(db.skel, motion);
        const auto q = measure_quality<double>(pos, db.joint_count(), motion.frame_time, quality_joints::for_skeleton(db.skel), desired);
        j["quality"] = {{"trajectory_error", round4(q.trajectory_error)}, {"physics_error", round4(q.physics_error)},
                        {"foot_skating", round4(q.foot_skating)}, {"joint_jump", round4(q.joint_jump)}};
        j["timing_ms"] = {{"total", round4(ms)}};
        j["warnings"] = warnings;
        io::write_file_atomic(o->report, j.dump(1) + "\n");
        return 0;
    }};
}

}  // namespace s2m::cli
