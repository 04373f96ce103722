// The pipeline bindings of s2m_wasm: story (or schedule) to motion in the browser, with the
// pipeline the program runs (include/s2m/pipeline.hpp).
//
//   Module.loadDatabase(bytes)                      -> {ok, clips, frames, joints, error}; data/default.s2mdb
//   Module.loadTransitionNetwork(bytes)             -> {ok, tokens, stateWidth, inputWidth, passes, schedule,
//                                                      context, maxTransition, error}: the transition network
//                                                      (data/pmt.safetensors) for blend "pmt"; tokens is its
//                                                      window (81), passes the masks its ONNX graph takes
//   Module.generate(story, scene, seed, blend)      -> {ok, frameCount, fps, ms, report, error}: report is
//                                                      the JSON text `s2m generate --report` writes; scene
//                                                      a scene's JSON text or null; blend "inertial",
//                                                      "none", "slerp" or "pmt" (the transition network on
//                                                      our kernels, synchronous: needs loadTransitionNetwork);
//                                                      needs loadLexicon and loadDatabase
//   Module.generateSchedule(schedule, scene, seed, blend) -> the same from a ready schedule (JSON text),
//                                                      e.g. one an LlmConversation produced
//   Module.skeleton()                               -> {names, parents, offsets}: offsets [x, y, z, ...] in m
//   Module.frameRotations()                         -> Float32Array, frames x joints x (x, y, z, w), local
//   Module.frameTranslations()                      -> Float32Array, frames x joints x 3, local (root: world), m
//   Module.hipPositions()                           -> Float32Array, frames x (x, z): the Hips by FK, m
//   Module.bvh()                                    -> the last motion as BVH text (database unit)
//   Module.glb()                                    -> the last motion as binary glTF (Uint8Array)
//   Module.beginGeneration(story, scene, options)   -> {ok, error, generation}: blend "pmt" with the network
//                                                      run outside (onnxruntime-web), stepwise. options:
//                                                      {seed, schedule (JSON text: used instead of story),
//                                                      tokens (pad the network's inputs to this many tokens,
//                                                      for a graph of a fixed size; 0: no padding, each
//                                                      window its own length, for data/pmt.onnx, whose
//                                                      token axis is dynamic; default the network's window)}.
//                                                      generation:
//     .step()          -> {ok, done, requests: [{id, tokens, padded, length, x, kd, masks}], error}: runs the
//                         stream until transitions wait (requests) or the motion is done. Each request's
//                         inputs for the ONNX graph, T = `tokens` real tokens padded to P = `padded` (zeros
//                         flagged known after them): x [P x inputWidth], kd [P x 2], masks [passes x P x P]
//                         (additive, -1e9 hides a key; padded keys are hidden in every pass, so the real
//                         tokens' outputs are those of the unpadded window)
//     .complete(id, y) -> {ok, error}: y the graph's output [>= T x stateWidth] (rows past T ignored)
//     .reference(id)   -> Float32Array [T x stateWidth]: our kernels' output for the unpadded window (tests)
//     .timeNetwork(id, runs) -> [ms, ...]: our kernels' forward pass alone on request id's unpadded window,
//                         `runs` times (the in-browser benchmark, bench/browser_bench.mjs)
//     .result()        -> once done: what generate() returns (and the last motion, as generate() keeps it)
//     .delete()        -> frees it (embind)
// The last motion is kept (the page plays and scrubs it); a new generate() replaces it.
#include "js_util.hpp"
#include "schedulers.hpp"

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/db/bvh_export.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/db/gltf_export.hpp>
#include <s2m/io/bvh_writer.hpp>
#include <s2m/io/scene.hpp>
#include <s2m/io/schedule.hpp>
#include <s2m/nn/safetensors.hpp>
#include <s2m/pipeline.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using emscripten::val;

struct pipeline_state {
    std::shared_ptr<const s2m::motion_database> db;
    std::shared_ptr<s2m::pmt_transition> net;   // the transition network, bound to db's skeleton
    std::vector<std::byte> net_bytes;           // its weights (rebound when the database changes)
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
    if (b == "pmt") return s2m::blend_method::pmt;
    throw s2m::error("blend", "expected inertial, none, slerp or pmt, found '" + b + "'");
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

using steady = std::chrono::steady_clock;
double ms_since(steady::time_point t) { return std::chrono::duration<double, std::milli>(steady::now() - t).count(); }

s2m::pmt_transition& need_network(pipeline_state& st) {
    if (!st.net)
        throw s2m::error("blend", "pmt: no transition network: call loadTransitionNetwork(bytes of data/pmt.safetensors) first");
    return *st.net;
}

/// One generation: the plan, the report being written, the frames kept, the stream. Synchronous
/// (generate) or stepwise (beginGeneration). Owns what it points to: heap-allocated, never moved.
struct generation_job {
    steady::time_point t0 = steady::now();
    std::shared_ptr<const s2m::motion_database> db;
    std::shared_ptr<s2m::pmt_transition> net;
    s2m::pipeline_options po;
    s2m::story_plan plan;
    std::ostringstream report;
    std::unique_ptr<s2m::report_writer> writer;
    s2m::clip motion;
    std::vector<float> hips;
    std::unique_ptr<keeping_sink> sink;
    std::unique_ptr<s2m::motion_generation> gen;
    double blend_ms = 0;   // the transition network (ours, or outside between steps)

    generation_job(const std::optional<std::string>& story, const std::optional<std::string>& schedule_text, const val& scene_json,
                   double seed, s2m::blend_method blend) {
        auto& st = state();
        st.ready();
        db = st.db;
        if (blend == s2m::blend_method::pmt) {
            need_network(st);
            net = st.net;
        }
        const s2m::scene sc = scene_arg(scene_json);
        po.seed = seed >= 0 ? std::uint64_t(seed) : 0;
        po.blend = blend;
        if (schedule_text) {
            plan = st.planner->plan(s2m::parse_schedule(*schedule_text, "schedule.json"), sc, *st.matcher, po, "schedule.json");
        } else {
            plan = st.planner->plan_story(*story, sc, s2m::wasm::shared().need_rules(), *st.matcher, po);
            if (plan.schedule.actions.empty()) throw s2m::error("story", "the story has no action the scheduler could find");
        }
        if (plan.frame_count == 0) throw s2m::error("story", "nothing to animate (no actions)");
        motion.joint_count = db->joint_count();
        motion.frame_time = plan.frame_time;
        motion.name = "story";
        writer = std::make_unique<s2m::report_writer>(report, *db, plan, po.seed, po.blend);
        sink = std::make_unique<keeping_sink>(keeping_sink{&motion, writer.get(), &hips, s2m::quality_joints::for_skeleton(db->skel).hips});
    }

    /// The whole motion at once; pmt on our kernels.
    void run_sync() {
        s2m::transition_blender blender;
        if (net) {
            s2m::transition_blender inner = s2m::pmt_blender(*net);
            blender = [this, inner](const s2m::transition_window& w, std::span<s2m::quatd> rot, std::span<s2m::vec3d> trans) {
                const auto b0 = steady::now();
                inner(w, rot, trans);
                blend_ms += ms_since(b0);
            };
        }
        gen = std::make_unique<s2m::motion_generation>(*db, plan, po, s2m::arrival_options{}, blender);
        if (!gen->step(*sink)) throw s2m::error("generate", "transitions wait for answers (internal)");
    }

    /// The result object of generate(); the motion becomes the module's last motion.
    val finish(val r) {
        auto& st = state();
        const s2m::generation_result g = gen->result();
        s2m::generation_timing t;
        t.schedule = plan.timing.schedule;
        t.path = plan.timing.path;
        t.retrieval = plan.timing.candidates + std::max(0.0, g.retrieval_ms - (gen_outside_ ? 0.0 : blend_ms));
        t.blend = blend_ms;
        t.total = ms_since(t0);
        nlohmann::ordered_json arrivals = nlohmann::ordered_json::array();
        for (const auto& a : g.arrivals)
            arrivals.push_back({{"action", a.action}, {"frame", a.frame}, {"distance", std::round(a.distance * 1e4) / 1e4}, {"reached", a.reached}});
        writer->finish(g.quality, t, arrivals);
        st.last = std::move(motion);
        st.hips = std::move(hips);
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
        return r;
    }

    bool gen_outside_ = false;   // stepwise: blend_ms is time outside step(), not inside retrieval
};

val failed_result(val o) {
    if (!o["ok"].as<bool>()) {
        o.set("frameCount", 0);
        o.set("report", std::string());
    }
    return o;
}

val run(const std::optional<std::string>& story, const std::optional<std::string>& schedule_text, const val& scene_json,
        double seed, const std::string& blend) {
    return failed_result(s2m::wasm::guarded([&](val& r) {
        generation_job job(story, schedule_text, scene_json, seed, blend_arg(blend));
        job.run_sync();
        job.finish(r);
    }));
}

val generate(const std::string& story, const val& scene_json, double seed, const std::string& blend) {
    return run(story, std::nullopt, scene_json, seed, blend);
}
val generate_schedule(const std::string& schedule, const val& scene_json, double seed, const std::string& blend) {
    return run(std::nullopt, schedule, scene_json, seed, blend);
}

/// A Float32Array copy of `n` floats.
val float_array(const float* p, std::size_t n) {
    return val::global("Float32Array").new_(emscripten::typed_memory_view(n, p)).call<val>("slice");
}

/// The stepwise generation with the network outside (Module.beginGeneration).
class pmt_generation {
public:
    val begin(const val& story, const val& scene_json, const val& options) {
        return s2m::wasm::guarded([&](val&) {
            if (job_) throw s2m::error("beginGeneration", "this generation has begun already");
            const bool has = !options.isNull() && !options.isUndefined();
            double seed = 0;
            std::optional<std::string> schedule;
            if (has && !options["seed"].isUndefined() && !options["seed"].isNull()) seed = options["seed"].as<double>();
            if (has && options["schedule"].isString()) schedule = options["schedule"].as<std::string>();
            std::optional<std::string> text;
            if (!schedule) {
                if (!story.isString()) throw s2m::error("beginGeneration", "expected the story's text (or options.schedule)");
                text = story.as<std::string>();
            }
            auto job = std::make_unique<generation_job>(text, schedule, scene_json, seed, s2m::blend_method::pmt);
            tokens_ = job->net->network().max_tokens();
            if (has && !options["tokens"].isUndefined() && !options["tokens"].isNull()) {
                const double t = options["tokens"].as<double>();
                if (!(t >= 0 && t <= 4096)) throw s2m::error("beginGeneration", "options.tokens must be 0 (no padding) to 4096");
                tokens_ = std::size_t(t);
            }
            job->gen_outside_ = true;
            job->gen = std::make_unique<s2m::motion_generation>(*job->db, job->plan, job->po);
            job_ = std::move(job);
        });
    }

    val step() {
        return s2m::wasm::guarded([&](val& r) {
            auto& job = need();
            if (waiting_since_) job.blend_ms += ms_since(*waiting_since_), waiting_since_.reset();
            const bool done = job.gen->step(*job.sink);
            r.set("done", done);
            val requests = val::array();
            if (!done) {
                const auto b0 = steady::now();
                for (const auto& q : job.gen->stream().pending()) requests.call<void>("push", inputs(q));
                job.blend_ms += ms_since(b0);
                waiting_since_ = steady::now();
            }
            r.set("requests", requests);
            r.set("error", std::string());
        });
    }

    val complete(double id, const val& y) {
        return s2m::wasm::guarded([&](val&) {
            auto& job = need();
            const auto b0 = steady::now();
            const s2m::transition_request q = pending(id);
            const std::size_t S = job.net->layout().state_width, T = q.window_frames();
            std::vector<float> out = emscripten::convertJSArrayToNumberVector<float>(y);
            if (out.size() < T * S)
                throw s2m::error("complete", "request " + std::to_string(q.id) + " needs at least " + std::to_string(T * S) +
                                                  " values (" + std::to_string(T) + " tokens x " + std::to_string(S) + "), found " +
                                                  std::to_string(out.size()));
            for (std::size_t i = 0; i < T * S; ++i)
                if (!std::isfinite(out[i])) throw s2m::error("complete", "request " + std::to_string(q.id) + ": the output is not finite");
            prepare(q);   // finish() reads what prepare() computed for this window
            job.net->finish(std::span<const float>(out.data(), T * S), q.length, rot_, trans_);
            job.gen->stream().complete(q.id, rot_, trans_);
            job.blend_ms += ms_since(b0);
        });
    }

    val reference(double id) {
        auto& job = need();
        const s2m::transition_request q = pending(id);
        const std::size_t S = job.net->layout().state_width, T = q.window_frames();
        const auto x = prepare(q);
        std::vector<float> y(T * S);
        job.net->network().forward(x, T, y);
        return float_array(y.data(), y.size());
    }

    val time_network(double id, double runs) {
        auto& job = need();
        const s2m::transition_request q = pending(id);
        const std::size_t S = job.net->layout().state_width, T = q.window_frames();
        const auto x = prepare(q);
        std::vector<float> y(T * S);
        val out = val::array();
        const int n = runs >= 1 && runs <= 1000 ? int(runs) : 1;
        for (int i = 0; i < n; ++i) {
            const auto t0 = steady::now();
            job.net->network().forward(x, T, y);
            out.call<void>("push", ms_since(t0));
        }
        return out;
    }

    val result() {
        return failed_result(s2m::wasm::guarded([&](val& r) {
            auto& job = need();
            if (!job.gen->done()) throw s2m::error("result", "the generation is not done: step() and complete() until done");
            if (waiting_since_) job.blend_ms += ms_since(*waiting_since_), waiting_since_.reset();
            job.finish(r);
            job_.reset();
        }));
    }

private:
    std::unique_ptr<generation_job> job_;
    std::size_t tokens_ = 0;
    std::optional<steady::time_point> waiting_since_;
    std::vector<s2m::quatd> rot_;
    std::vector<s2m::vec3d> trans_;
    std::vector<float> x_, kd_, masks_;
    std::vector<unsigned char> gen_, hidden_;

    generation_job& need() {
        if (!job_) throw s2m::error("generation", "not begun, or its result() was taken");
        return *job_;
    }
    s2m::transition_request pending(double id) {
        for (const auto& q : need().gen->stream().pending())
            if (double(q.id) == id) return q;
        throw s2m::error("complete", "request " + std::to_string(std::int64_t(id)) + " is not pending");
    }
    std::span<const float> prepare(const s2m::transition_request& q) {
        auto& job = need();
        if (q.context != job.net->context())
            throw s2m::error("pmt", "the transition window has " + std::to_string(q.context) + " context frames, the network takes " +
                                        std::to_string(job.net->context()));
        const s2m::transition_window w = job.gen->stream().window(q);
        const std::size_t J = job.db->joint_count();
        rot_.resize(q.length * J);
        trans_.resize(q.length * J);
        return job.net->prepare(w.rotations, w.translations, q.length, rot_, trans_);
    }
    /// The ONNX graph's inputs for request q, padded to tokens_.
    val inputs(const s2m::transition_request& q) {
        auto& job = need();
        auto& nw = job.net->network();
        const std::size_t T = q.window_frames(), P = tokens_ == 0 ? T : tokens_, W = nw.input_width(), S = nw.output_width();
        if (T > P) throw s2m::error("pmt", "a window of " + std::to_string(T) + " tokens does not fit the graph's " + std::to_string(P));
        const auto x = prepare(q);
        x_.assign(P * W, 0.f);
        std::copy(x.begin(), x.end(), x_.begin());
        gen_.assign(P, 0);
        for (std::size_t t = 0; t < T; ++t) gen_[t] = x[t * W + S] > 0.5f;
        kd_.assign(P * 2, 0.f);
        s2m::nn::keyframe_distances(std::span<const unsigned char>(gen_.data(), T), std::span<float>(kd_.data(), T * 2));
        const std::size_t passes = mask_count(nw);
        const bool progressive = nw.schedule() != s2m::nn::mask_schedule::none;
        masks_.assign(passes * P * P, 0.f);
        hidden_.assign(T, 0);
        const float hide = s2m::nn::progressive_mask_transformer::hidden_logit;
        for (std::size_t s = 0; s < passes; ++s) {
            if (progressive) s2m::nn::central_hidden(std::span<const unsigned char>(gen_.data(), T), s, passes, hidden_);
            float* m = masks_.data() + s * P * P;
            for (std::size_t j = 0; j < P; ++j) m[j] = j >= T || hidden_[j] ? hide : 0.f;
            for (std::size_t i = 1; i < P; ++i) std::memcpy(m + i * P, m, P * sizeof(float));
        }
        val o = val::object();
        o.set("id", double(q.id));
        o.set("tokens", double(T));
        o.set("padded", double(P));
        o.set("length", double(q.length));
        o.set("x", float_array(x_.data(), x_.size()));
        o.set("kd", float_array(kd_.data(), kd_.size()));
        o.set("masks", float_array(masks_.data(), masks_.size()));
        return o;
    }

public:
    static std::size_t mask_count(const s2m::nn::progressive_mask_transformer& nw) {
        return nw.schedule() == s2m::nn::mask_schedule::layer ? nw.layers() : nw.iterations();
    }
};

val begin_generation(const val& story, const val& scene_json, const val& options) {
    val g = val::module_property("PmtGeneration").new_();
    val r = g.call<val>("begin", story, scene_json, options);
    if (!r["ok"].as<bool>()) {
        g.call<void>("delete");
        return r;
    }
    r.set("generation", g);
    return r;
}

/// The network bound to the current database's skeleton.
void bind_network(pipeline_state& st) {
    st.net.reset();
    if (st.net_bytes.empty() || !st.db) return;
    st.net = std::make_shared<s2m::pmt_transition>(s2m::nn::safetensors::parse(st.net_bytes, "pmt.safetensors"), st.db->skel);
}

val load_transition_network(const std::string& bytes) {
    return s2m::wasm::guarded([&](val& r) {
        auto& st = state();
        if (!st.db) throw s2m::error("loadTransitionNetwork", "no database: call loadDatabase first (the network binds to its skeleton)");
        std::vector<std::byte> b(bytes.size());
        std::memcpy(b.data(), bytes.data(), bytes.size());
        auto net = std::make_shared<s2m::pmt_transition>(s2m::nn::safetensors::parse(b, "pmt.safetensors"), st.db->skel);
        st.net = std::move(net);
        st.net_bytes = std::move(b);
        auto& nw = st.net->network();
        r.set("tokens", double(nw.max_tokens()));
        r.set("stateWidth", double(nw.output_width()));
        r.set("inputWidth", double(nw.input_width()));
        r.set("passes", double(pmt_generation::mask_count(nw)));
        r.set("schedule", std::string(nw.schedule() == s2m::nn::mask_schedule::iteration ? "iteration"
                                      : nw.schedule() == s2m::nn::mask_schedule::layer   ? "layer"
                                                                                          : "none"));
        r.set("context", double(st.net->context()));
        r.set("maxTransition", double(st.net->max_length()));
        r.set("error", std::string());
    });
}

val load_database(const std::string& bytes) {
    val o = s2m::wasm::guarded([&](val& r) {
        auto& st = state();
        auto db = std::make_shared<const s2m::motion_database>(s2m::load_database(bytes, "default.s2mdb"));
        st.matcher.reset();   // built on the old database: rebuilt on the next generate()
        st.planner.reset();
        st.encoder.reset();
        st.db = std::move(db);
        try {
            bind_network(st);   // the network, if loaded, on the new skeleton
        } catch (const s2m::error&) {
            st.net.reset();     // a skeleton without the network's joints: pmt needs another network
        }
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
val float_array(const std::vector<float>& v) { return float_array(v.data(), v.size()); }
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
    const std::vector<std::byte> bytes = s2m::gltf::write_glb(st.db->skel, st.last, s2m::gltf_export_options(*st.db));
    return val::global("Uint8Array")
        .new_(emscripten::typed_memory_view(bytes.size(), reinterpret_cast<const unsigned char*>(bytes.data())))
        .call<val>("slice");
}

}  // namespace

EMSCRIPTEN_BINDINGS(s2m_pipeline) {
    emscripten::function("loadDatabase", &load_database);
    emscripten::function("generate", &generate);
    emscripten::function("generateSchedule", &generate_schedule);
    emscripten::function("loadTransitionNetwork", &load_transition_network);
    emscripten::function("beginGeneration", &begin_generation);
    emscripten::class_<pmt_generation>("PmtGeneration")
        .constructor<>()
        .function("begin", &pmt_generation::begin)
        .function("step", &pmt_generation::step)
        .function("complete", &pmt_generation::complete)
        .function("reference", &pmt_generation::reference)
        .function("timeNetwork", &pmt_generation::time_network)
        .function("result", &pmt_generation::result);
    emscripten::function("skeleton", &skeleton);
    emscripten::function("frameRotations", &frame_rotations);
    emscripten::function("frameTranslations", &frame_translations);
    emscripten::function("hipPositions", &hip_positions);
    emscripten::function("bvh", &bvh_text);
    emscripten::function("glb", &glb_bytes);
}
