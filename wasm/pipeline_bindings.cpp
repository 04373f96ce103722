// The pipeline bindings of s2m_wasm: story (or schedule) to motion in the browser, with the
// pipeline the program runs (include/s2m/pipeline.hpp).
//
//   Module.loadDatabase(bytes)                      -> {ok, clips, frames, joints, error}; data/default.s2mdb
//   Module.generate(story, scene, seed, blend)      -> {ok, frameCount, fps, ms, report, error}: report is
//                                                      the JSON text `s2m generate --report` writes; scene
//                                                      a scene's JSON text or null; blend "inertial",
//                                                      "none" or "slerp"; needs loadLexicon and loadDatabase
//   Module.generateSchedule(schedule, scene, seed, blend) -> the same from a ready schedule (JSON text),
//                                                      e.g. one an LlmConversation produced
//   Module.skeleton()                               -> {names, parents, offsets}: offsets [x, y, z, ...] in m
//   Module.frameRotations()                         -> Float32Array, frames x joints x (x, y, z, w), local
//   Module.frameTranslations()                      -> Float32Array, frames x joints x 3, local (root: world), m
//   Module.hipPositions()                           -> Float32Array, frames x (x, z): the Hips by FK, m
//   Module.bvh()                                    -> the last motion as BVH text (database unit)
//   Module.glb()                                    -> the last motion as binary glTF (Uint8Array)
// The last motion is kept (the page plays and scrubs it); a new generate() replaces it.
#include "js_util.hpp"
#include "schedulers.hpp"

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/bvh_export.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/io/bvh_writer.hpp>
#include <s2m/io/gltf_writer.hpp>
#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/pipeline.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <chrono>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using emscripten::val;

struct pipeline_state {
    std::unique_ptr<s2m::motion_database> db;
    std::unique_ptr<s2m::lexical_encoder> encoder;
    std::unique_ptr<s2m::text_matcher<s2m::lexical_encoder>> matcher;
    std::unique_ptr<s2m::story_planner> planner;
    const s2m::lexicon* planned_with = nullptr;   // the lexicon the encoder and planner were built on
    s2m::clip last;
    std::vector<float> rotations, translations, hips;

    void ready() {
        auto& sh = s2m::wasm::shared();
        if (!sh.lex) throw s2m::error("generate", "no lexicon: call loadLexicon(bytes of data/lexicon.s2mlex) first");
        if (!db) throw s2m::error("generate", "no database: call loadDatabase(bytes of data/default.s2mdb) first");
        if (planned_with != sh.lex.get() || !matcher) {
            encoder = std::make_unique<s2m::lexical_encoder>(*sh.lex);
            matcher = std::make_unique<s2m::text_matcher<s2m::lexical_encoder>>(*encoder, *db);
            planner = std::make_unique<s2m::story_planner>(*db, *sh.lex);
            planned_with = sh.lex.get();
        }
    }
};

pipeline_state& state() {
    static pipeline_state s;
    return s;
}

s2m::scene scene_arg(const val& scene_json) {
    if (scene_json.isNull() || scene_json.isUndefined()) return s2m::default_scene();
    if (!scene_json.isString()) throw s2m::error("scene.json", "expected the scene's JSON text, or null for the built-in scene");
    return s2m::parse_scene(scene_json.as<std::string>(), "scene.json");
}

s2m::blend_method blend_arg(const std::string& b) {
    if (b.empty() || b == "inertial") return s2m::blend_method::inertial;
    if (b == "none") return s2m::blend_method::none;
    if (b == "slerp") return s2m::blend_method::slerp;
    if (b == "pmt") throw s2m::error("blend", "pmt: the transition network is not trained yet in this version; use inertial");
    throw s2m::error("blend", "expected inertial, none or slerp, found '" + b + "'");
}

/// Keeps every frame and writes the report.
struct keeping_sink {
    s2m::clip* motion;
    s2m::report_writer* report;
    std::vector<float>* hips;
    std::size_t hips_joint;
    void frame(const s2m::stream_frame& f) {
        motion->append(s2m::pose_view<double>(*f.world_pose));
        hips->push_back(float(f.positions[hips_joint].x()));
        hips->push_back(float(f.positions[hips_joint].z()));
    }
    void segment(const s2m::motion_segment& s) { report->segment(s); }
};

val run(const std::optional<std::string>& story, const std::optional<std::string>& schedule_text, const val& scene_json,
        double seed, const std::string& blend) {
    val o = s2m::wasm::guarded([&](val& r) {
        const auto t0 = std::chrono::steady_clock::now();
        auto& st = state();
        st.ready();
        const s2m::scene sc = scene_arg(scene_json);
        s2m::pipeline_options po;
        po.seed = seed >= 0 ? std::uint64_t(seed) : 0;
        po.blend = blend_arg(blend);
        s2m::story_plan plan;
        if (schedule_text) {
            plan = st.planner->plan(s2m::parse_schedule(*schedule_text, "schedule.json"), sc, *st.matcher, po, "schedule.json");
        } else {
            plan = st.planner->plan_story(*story, sc, s2m::wasm::shared().need_rules(), *st.matcher, po);
            if (plan.schedule.actions.empty()) throw s2m::error("story", "the story has no action the scheduler could find");
        }
        if (plan.frame_count == 0) throw s2m::error("story", "nothing to animate (no actions)");
        st.last = s2m::clip{};
        st.last.joint_count = st.db->joint_count();
        st.last.frame_time = plan.frame_time;
        st.last.name = "story";
        st.hips.clear();
        std::ostringstream report;
        s2m::report_writer writer(report, *st.db, plan, po.seed, po.blend);
        keeping_sink sink{&st.last, &writer, &st.hips, s2m::quality_joints::for_skeleton(st.db->skel).hips};
        const auto g = s2m::generate_motion(*st.db, plan, po, sink);
        s2m::generation_timing t;
        t.schedule = plan.timing.schedule;
        t.path = plan.timing.path;
        t.retrieval = plan.timing.candidates + g.retrieval_ms;
        t.total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        nlohmann::ordered_json arrivals = nlohmann::ordered_json::array();
        for (const auto& a : g.arrivals)
            arrivals.push_back({{"action", a.action}, {"frame", a.frame}, {"distance", std::round(a.distance * 1e4) / 1e4}, {"reached", a.reached}});
        writer.finish(g.quality, t, arrivals);
        st.rotations.resize(st.last.rotations.size() * 4);
        st.translations.resize(st.last.translations.size() * 3);
        for (std::size_t i = 0; i < st.last.rotations.size(); ++i) {
            const auto& q = st.last.rotations[i];
            st.rotations[4 * i] = float(q.x()), st.rotations[4 * i + 1] = float(q.y());
            st.rotations[4 * i + 2] = float(q.z()), st.rotations[4 * i + 3] = float(q.w());
        }
        for (std::size_t i = 0; i < st.last.translations.size(); ++i)
            for (int a = 0; a < 3; ++a) st.translations[3 * i + std::size_t(a)] = float(st.last.translations[i][a]);
        r.set("frameCount", double(st.last.frame_count()));
        r.set("fps", 1.0 / plan.frame_time);
        r.set("ms", t.total);
        r.set("report", report.str());
        r.set("error", std::string());
    });
    if (!o["ok"].as<bool>()) {
        o.set("frameCount", 0);
        o.set("report", std::string());
    }
    return o;
}

val generate(const std::string& story, const val& scene_json, double seed, const std::string& blend) {
    return run(story, std::nullopt, scene_json, seed, blend);
}
val generate_schedule(const std::string& schedule, const val& scene_json, double seed, const std::string& blend) {
    return run(std::nullopt, schedule, scene_json, seed, blend);
}

val load_database(const std::string& bytes) {
    val o = s2m::wasm::guarded([&](val& r) {
        auto& st = state();
        auto db = std::make_unique<s2m::motion_database>(s2m::load_database(bytes, "default.s2mdb"));
        st.matcher.reset();   // built on the old database: rebuilt on the next generate()
        st.planner.reset();
        st.encoder.reset();
        st.db = std::move(db);
        r.set("clips", double(st.db->clips.size()));
        r.set("frames", double(st.db->frame_count()));
        r.set("joints", double(st.db->joint_count()));
        r.set("error", std::string());
    });
    return o;
}

val skeleton() {
    auto& st = state();
    val o = val::object();
    val names = val::array(), parents = val::array(), offsets = val::array();
    if (st.db)
        for (std::size_t j = 0; j < st.db->joint_count(); ++j) {
            names.call<void>("push", st.db->skel.names[j]);
            parents.call<void>("push", st.db->skel.parents[j]);
            for (int a = 0; a < 3; ++a) offsets.call<void>("push", st.db->skel.offsets[j][a]);
        }
    o.set("names", names);
    o.set("parents", parents);
    o.set("offsets", offsets);
    return o;
}

/// A copy of a float vector as a Float32Array (the view into the heap would move when it grows).
val float_array(const std::vector<float>& v) {
    return val::global("Float32Array").new_(emscripten::typed_memory_view(v.size(), v.data())).call<val>("slice");
}
val frame_rotations() { return float_array(state().rotations); }
val frame_translations() { return float_array(state().translations); }
val hip_positions() { return float_array(state().hips); }

std::string bvh_text() {
    auto& st = state();
    if (!st.db || st.last.frame_count() == 0) return {};
    return s2m::bvh::write(s2m::to_bvh_document(*st.db, st.last));
}
val glb_bytes() {
    auto& st = state();
    if (!st.db || st.last.frame_count() == 0) return val::global("Uint8Array").new_(0);
    s2m::gltf::write_options go;
    go.copyright = "motion: Bandai Namco Research Motion Dataset, CC BY-NC 4.0";
    std::vector<std::size_t> translated(st.db->translated_joints.begin(), st.db->translated_joints.end());
    for (std::size_t j = 0; j < st.db->joint_count(); ++j)
        if (st.db->skel.parents[j] < 0 && std::find(translated.begin(), translated.end(), j) == translated.end()) translated.push_back(j);
    std::sort(translated.begin(), translated.end());
    go.translated_joints = translated;
    const std::vector<std::byte> bytes = s2m::gltf::write_glb(st.db->skel, st.last, go);
    return val::global("Uint8Array")
        .new_(emscripten::typed_memory_view(bytes.size(), reinterpret_cast<const unsigned char*>(bytes.data())))
        .call<val>("slice");
}

}  // namespace

EMSCRIPTEN_BINDINGS(s2m_pipeline) {
    emscripten::function("loadDatabase", &load_database);
    emscripten::function("generate", &generate);
    emscripten::function("generateSchedule", &generate_schedule);
    emscripten::function("skeleton", &skeleton);
    emscripten::function("frameRotations", &frame_rotations);
    emscripten::function("frameTranslations", &frame_translations);
    emscripten::function("hipPositions", &hip_positions);
    emscripten::function("bvh", &bvh_text);
    emscripten::function("glb", &glb_bytes);
}
