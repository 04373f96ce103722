// s2m generate [--story FILE|-] [--schedule FILE] [--scene FILE] [--db FILE] [--seed N] [--out FILE.bvh]
//              [--gltf FILE.glb] [--report FILE.json] [--llm URL --model NAME] [--blend pmt|inertial|none]
//              [--quiet]
// s2m generate --batch FILE.jsonl --out-dir DIR [--shard I/N] [...]
//
// Story (or a ready schedule) to motion with the pipeline (include/s2m/pipeline.hpp). The three
// outputs stream: the BVH and the report are written frame by frame under temporary names, the GLB
// is spooled and assembled at the end, and all three are renamed onto their names only when the
// whole motion is done. Batch mode loads the database and lexicon once and runs one record per
// line; a bad record is reported (`error: FILE:LINE: ...`) and the others still run.
#include "commands.hpp"
#include "data_files.hpp"
#include "http_transport.hpp"

#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/bvh_export.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/db/gltf_export.hpp>
#include <s2m/io/bvh_writer.hpp>
#include <s2m/io/file.hpp>
#include <s2m/io/gltf_writer.hpp>
#include <s2m/pipeline.hpp>
#include <s2m/schedule/default_story.hpp>
#include <s2m/schedule/llm_scheduler.hpp>
#include <s2m/schedule/rule_scheduler.hpp>
#include <s2m/text/lexical_encoder.hpp>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <unistd.h>

namespace s2m::cli {

namespace {

using clock_type = std::chrono::steady_clock;
double ms_since(clock_type::time_point t0) {
    return std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
}

/// The rule-based or the LLM scheduler behind one type, for story_pipeline.
struct any_scheduler {
    std::function<action_schedule(std::string_view, const scene&)> run;
    action_schedule schedule(std::string_view story, const scene& sc) const { return run(story, sc); }
};

/// A story must be text: not empty, no NUL byte, valid UTF-8 (errors name the byte offset).
void check_story_text(std::string_view text, const std::string& name) {
    bool blank = true;
    for (std::size_t i = 0; i < text.size();) {
        const auto c = static_cast<unsigned char>(text[i]);
        if (c == 0) throw s2m::error(name + "@" + std::to_string(i), "not a text file (a NUL byte)");
        std::size_t len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        if (len == 0 || i + len > text.size())
            throw s2m::error(name + "@" + std::to_string(i), "not UTF-8 text");
        for (std::size_t k = 1; k < len; ++k)
            if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80)
                throw s2m::error(name + "@" + std::to_string(i), "not UTF-8 text");
        if (len > 1 || !std::isspace(c)) blank = false;
        i += len;
    }
    if (blank) throw s2m::error(name, "the story is empty");
}

std::string arrival_warning(const arrival& a) {
    char b[128];
    std::snprintf(b, sizeof b, "action %zu: the character came no nearer than %.2f m to its place", a.action, a.distance);
    return b;
}

/// The BVH, GLB and report of one generation, streamed; nothing appears under the final names
/// until commit().
class output_files {
public:
    output_files(const motion_database& db, const story_plan& plan, const pipeline_options& o,
                 const std::optional<std::filesystem::path>& bvh_path, const std::optional<std::filesystem::path>& glb_path,
                 const std::optional<std::filesystem::path>& report_path)
        : db_(&db), glb_path_(glb_path) {
        if (bvh_path) {
            bvh_.emplace(*bvh_path);
            channels_ = bvh_export_channels(db);
            bvh_writer_ = std::make_unique<bvh::writer>(db.skel, channels_, db.file_meters_per_unit);
            line_.clear();
            bvh_writer_->header(line_, plan.frame_count, plan.frame_time);
            bvh_->stream() << line_;
        }
        if (glb_path) {
            glb_.emplace(db.skel, plan.frame_time, gltf_export_options(db));
        }
        if (report_path) {
            report_file_.emplace(*report_path);
            report_.emplace(report_file_->stream(), db, plan, o.seed, o.blend);
        }
    }

    void frame(const stream_frame& f) {
        if (bvh_) {
            line_.clear();
            bvh_writer_->frame(line_, pose_view<double>(*f.world_pose));
            bvh_->stream() << line_;
        }
        if (glb_) glb_->add_frame(*f.world_pose);
    }
    void segment(const motion_segment& s) {
        if (report_) report_->segment(s);
    }

    void commit(const generation_result& r, generation_timing t, clock_type::time_point start) {
        const auto w0 = clock_type::now();
        if (bvh_) bvh_->check();
        if (glb_) glb_->finish(*glb_path_);
        if (bvh_) bvh_->commit();
        t.write += ms_since(w0);
        t.total = ms_since(start);
        if (report_) {
            nlohmann::ordered_json arrivals = nlohmann::ordered_json::array();
            for (const auto& a : r.arrivals) {
                arrivals.push_back({{"action", a.action}, {"frame", a.frame}, {"distance", round4(a.distance)}, {"reached", a.reached}});
            }
            std::vector<std::string> warnings;
            for (const auto& a : r.arrivals)
                if (!a.reached)
                    warnings.push_back(arrival_warning(a));
            report_->finish(r.quality, t, arrivals, warnings);
            report_file_->commit();
        }
    }

private:
    const motion_database* db_;
    std::optional<std::filesystem::path> glb_path_;
    std::optional<io::atomic_output> bvh_;
    std::vector<bvh::joint_channels> channels_;
    std::unique_ptr<bvh::writer> bvh_writer_;
    std::string line_;
    std::optional<gltf::glb_stream_writer> glb_;
    std::optional<io::atomic_output> report_file_;
    std::optional<report_writer> report_;
};

/// A progress bar on stderr, redrawn at most every 100 ms.
struct progress_bar {
    bool enabled = false;
    std::string label;
    clock_type::time_point last{};
    void operator()(std::size_t done, std::size_t total) {
        if (!enabled || total == 0) return;
        const auto now = clock_type::now();
        if (done < total && now - last < std::chrono::milliseconds(100)) return;
        last = now;
        const int width = 30, filled = int(double(width) * double(done) / double(total));
        std::fprintf(stderr, "\r%s [%s%s] %3d%% %zu/%zu frames", label.c_str(), std::string(std::size_t(filled), '#').c_str(),
                     std::string(std::size_t(width - filled), ' ').c_str(), int(100.0 * double(done) / double(total)), done,
                     total);
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    }
};

struct options {
    std::string story, schedule, scene, db, out = "out.bvh", gltf, report, llm, model, llm_timeout = "60", blend = "inertial",
                                            radius = "0.3", batch, out_dir, shard, weights;
    std::uint64_t seed = 0;
    bool quiet = false, no_gltf = false, no_report = false;
};

/// What every generation of one run shares: the database, lexicon, encoder, schedulers, pipeline.
class generator {
public:
    explicit generator(const options& o)
        : o_(o), db_(load_database_file(o.db.empty() ? data_file("default.s2mdb") : std::filesystem::path(o.db))),
          lex_(lexicon::load(data_file("lexicon.s2mlex"))), encoder_(lex_), matcher_(encoder_, db_),
          rules_(lex_, vocabulary()), pipe_(db_, lex_, scheduler_, matcher_) {
        double timeout = 0;
        if (!o.llm.empty()) {
            if (o.llm.rfind("http://", 0) != 0 && o.llm.rfind("https://", 0) != 0)
                throw s2m::error("--llm", "expected an http:// or https:// URL, found '" + o.llm + "'");
            if (!parse_number(o.llm_timeout, timeout) || !(timeout > 0 && timeout <= 3600))
                throw s2m::error("--llm-timeout", "expected seconds from 0 to 3600, found '" + o.llm_timeout + "'");
            schedule::llm_options lo;
            lo.model = o.model.empty() ? "default" : o.model;
            llm_ = std::make_unique<llm_type>(http_transport{o.llm, timeout}, vocabulary(), rules_, lo);
            scheduler_.run = [this](std::string_view story, const scene& sc) { return llm_->schedule(story, sc); };
        } else {
            if (!o.model.empty()) throw s2m::error("--model", "needs --llm URL");
            scheduler_.run = [this](std::string_view story, const scene& sc) { return rules_.schedule(story, sc); };
        }
        if (o.blend == "none") popt_.blend = blend_method::none;
        else if (o.blend == "inertial") popt_.blend = blend_method::inertial;
        else if (o.blend == "slerp") popt_.blend = blend_method::slerp;
        else if (o.blend == "pmt") {
            popt_.blend = blend_method::pmt;
            pmt_.emplace(nn::safetensors::load(o.weights.empty() ? data_file("pmt.safetensors") : std::filesystem::path(o.weights)),
                         db_.skel);
        }
        else throw s2m::error("--blend", "expected pmt, inertial, slerp or none, found '" + o.blend + "'");
        if (!o.weights.empty() && o.blend != "pmt") throw s2m::error("--weights", "needs --blend pmt");
        if (!parse_number(o.radius, popt_.radius) || !(popt_.radius >= 0 && popt_.radius < 100))
            throw s2m::error("--radius", "expected meters from 0 to 100, found '" + o.radius + "'");
    }

    /// One generation. `story` xor `schedule_text` (with `schedule_name` for errors).
    void run(const std::optional<std::string>& story, const std::string& story_name, const std::optional<std::string>& schedule_text,
             const std::string& schedule_name, const std::optional<std::string>& scene_path, std::uint64_t seed,
             const std::optional<std::filesystem::path>& bvh, const std::optional<std::filesystem::path>& glb,
             const std::optional<std::filesystem::path>& report, bool progress, const std::string& label) {
        const auto start = clock_type::now();
        const scene sc = scene_path ? read_scene_file(*scene_path) : default_scene();
        pipeline_options po = popt_;
        po.seed = seed;
        story_plan plan;
        if (schedule_text) {
            plan = pipe_.plan_schedule(parse_schedule(*schedule_text, schedule_name), sc, po, schedule_name);
        } else {
            check_story_text(*story, story_name);
            plan = pipe_.plan_story(*story, sc, po);
            if (plan.schedule.actions.empty()) throw s2m::error(story_name, "the story has no action the scheduler could find");
        }
        if (plan.frame_count == 0) throw s2m::error(schedule_text ? schedule_name : story_name, "nothing to animate (no actions)");
        output_files out(db_, plan, po, bvh, glb, report);
        progress_bar bar{progress, label};
        double blend_ms = 0;   // the network's share, reported as timing_ms.blend
        transition_blender blender;
        if (pmt_)
            blender = [&blend_ms, inner = pmt_blender(*pmt_)](const transition_window& w, std::span<quatd> rot, std::span<vec3d> trans) {
                const auto t0 = clock_type::now();
                inner(w, rot, trans);
                blend_ms += std::chrono::duration<double, std::milli>(clock_type::now() - t0).count();
            };
        const generation_result r = pipe_.generate(plan, po, out, std::ref(bar), blender);
        generation_timing t;
        t.schedule = plan.timing.schedule;
        t.path = plan.timing.path;
        t.retrieval = plan.timing.candidates + r.retrieval_ms - blend_ms;
        t.blend = blend_ms;
        t.write = r.sink_ms;
        out.commit(r, t, start);
    }

private:
    using llm_type = schedule::llm_scheduler<http_transport, schedule::rule_scheduler>;
    const options& o_;
    motion_database db_;
    lexicon lex_;
    lexical_encoder encoder_;
    text_matcher<lexical_encoder> matcher_;
    schedule::rule_scheduler rules_;
    std::unique_ptr<llm_type> llm_;
    any_scheduler scheduler_;
    story_pipeline<any_scheduler, text_matcher<lexical_encoder>> pipe_;
    pipeline_options popt_;
    std::optional<pmt_transition> pmt_;

    /// The scheduler's motion vocabulary: the Bandai contents' meanings for the built-in database,
    /// else the database's own content descriptions (as `s2m schedule` does).
    std::vector<std::string> vocabulary() const {
        std::vector<std::string> v;
        if (o_.db.empty()) {
            for (const auto& [content, meaning] : bandai::content_meanings) v.emplace_back(meaning);
        } else {
            std::set<std::string> seen;
            for (const auto& c : db_.clips)
                if (seen.insert(c.labels.content).second) v.push_back(c.labels.content + " " + c.labels.text);
        }
        return v;
    }
};

std::filesystem::path with_suffix(const std::filesystem::path& p, const std::string& suffix) {
    std::filesystem::path out = p;
    out.replace_extension();
    out += suffix;
    return out;
}

/// "I/N" with 0 <= I < N.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
    const auto slash = s.find('/');
    double i = -1, n = -1;
    if (slash == std::string::npos || !parse_number(s.substr(0, slash), i) || !parse_number(s.substr(slash + 1), n) ||
        i != std::floor(i) || n != std::floor(n) || n < 1 || i < 0 || i >= n || n > 1e9)
        throw s2m::error("--shard", "expected I/N with 0 <= I < N, found '" + s + "'");
    return {std::size_t(i), std::size_t(n)};
}

int run_batch(const options& o) {
    if (o.out_dir.empty()) throw s2m::error("--batch", "needs --out-dir DIR");
    if (!o.story.empty() || !o.schedule.empty()) throw s2m::error("--batch", "cannot be combined with --story or --schedule");
    const auto [shard, shards] = o.shard.empty() ? std::pair<std::size_t, std::size_t>{0, 1} : parse_shard(o.shard);
    const std::string text = read_input(o.batch);
    const std::string name = o.batch == "-" ? "<stdin>" : o.batch;
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) throw s2m::error(o.out_dir, "cannot create the output folder: " + ec.message());
    generator gen(o);
    std::size_t done = 0, failed = 0, line_no = 0;
    std::set<std::string> ids;
    for (std::size_t pos = 0; pos < text.size();) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        std::string line = text.substr(pos, end - pos);
        pos = end + 1;
        const std::size_t index = line_no++;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (index % shards != shard) continue;
        const std::string where = name + ":" + std::to_string(index + 1);
        if (line.find_first_not_of(" \t") == std::string::npos) continue;   // blank lines are allowed
        try {
            const auto j = nlohmann::json::parse(line, nullptr, false);
            if (j.is_discarded() || !j.is_object()) throw s2m::error(where, "not a JSON object");
            auto field = [&](const char* k) -> const nlohmann::json* {
                const auto it = j.find(k);
                return it == j.end() || it->is_null() ? nullptr : &*it;
            };
            const auto* id = field("id");
            if (!id || !id->is_string()) throw s2m::error(where + ": /id", "expected a string");
            const std::string sid = id->get<std::string>();
            if (sid.empty() || sid.size() > 200 || sid.front() == '.' ||
                sid.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") != std::string::npos)
                throw s2m::error(where + ": /id", "expected 1-200 of A-Z a-z 0-9 . _ - (not starting with '.'), found '" + sid + "'");
            if (!ids.insert(sid).second) throw s2m::error(where + ": /id", "'" + sid + "' repeats an earlier record");
            const auto* story = field("story");
            if (!story || !story->is_string()) throw s2m::error(where + ": /story", "expected a string");
            std::optional<std::string> scene_path;
            if (const auto* s = field("scene")) {
                if (!s->is_string()) throw s2m::error(where + ": /scene", "expected a path or null");
                scene_path = s->get<std::string>();
            }
            std::uint64_t seed = o.seed;
            if (const auto* s = field("seed")) {
                if (!s->is_number_integer() || (s->is_number_integer() && s->get<long long>() < 0 && !s->is_number_unsigned()))
                    throw s2m::error(where + ": /seed", "expected a whole number >= 0");
                seed = s->get<std::uint64_t>();
            }
            const std::filesystem::path dir(o.out_dir);
            gen.run(story->get<std::string>(), where + ": /story", std::nullopt, "", scene_path, seed, dir / (sid + ".bvh"),
                    o.no_gltf ? std::nullopt : std::optional(dir / (sid + ".glb")),
                    o.no_report ? std::nullopt : std::optional(dir / (sid + ".report.json")), false, sid);
            ++done;
            if (!o.quiet) std::fprintf(stderr, "%s: %s done\n", where.c_str(), sid.c_str());
        } catch (const s2m::error& e) {
            ++failed;
            // Every message names the record's line, also when the error is in a file it names.
            const std::string what = e.what();
            std::fprintf(stderr, "error: %s\n", (what.rfind(where, 0) == 0 ? what : where + ": " + what).c_str());
        }
    }
    if (!o.quiet || failed) std::fprintf(stderr, "batch: %zu done, %zu failed (shard %zu/%zu)\n", done, failed, shard, shards);
    return failed ? 2 : 0;
}

}  // namespace

registered add_generate(CLI::App& app) {
    auto* cmd = app.add_subcommand("generate", "story (or a ready schedule) to motion: BVH, binary glTF and a report");
    auto o = std::make_shared<options>();
    cmd->add_option("--story", o->story, "story text file, or - for standard input; default: the built-in story");
    cmd->add_option("--schedule", o->schedule, "a ready schedule (JSON) instead of a story");
    cmd->add_option("--scene", o->scene, "scene file (JSON); default: the built-in scene");
    cmd->add_option("--db", o->db, "motion database (.s2mdb); default: the built-in one");
    cmd->add_option("--seed", o->seed, "seed of the random choice among the best matches")->default_val(0);
    cmd->add_option("--out", o->out, "output BVH file")->default_val("out.bvh");
    cmd->add_option("--gltf", o->gltf, "output binary glTF file; default: --out with .glb");
    cmd->add_option("--report", o->report, "output report (JSON); default: --out with .report.json");
    cmd->add_flag("--no-gltf", o->no_gltf, "write no binary glTF");
    cmd->add_flag("--no-report", o->no_report, "write no report");
    cmd->add_option("--llm", o->llm, "base URL of an OpenAI-compatible API for the scheduler (key from S2M_LLM_API_KEY)");
    cmd->add_option("--model", o->model, "the model name to ask for (with --llm)");
    cmd->add_option("--llm-timeout", o->llm_timeout, "seconds to wait for the LLM, per request")->default_val("60");
    cmd->add_option("--weights", o->weights, "the transition network's weights for --blend pmt (.safetensors); default: the built-in data/pmt.safetensors");
    cmd->add_option("--blend", o->blend, "transitions: inertial (default), none (cuts), slerp (cuts replaced by slerp, the in-betweening baseline) or pmt (the transition network)")
        ->default_val("inertial");
    cmd->add_option("--radius", o->radius, "the character's radius for path finding, m")->default_val("0.3");
    cmd->add_flag("--quiet", o->quiet, "no progress bar");
    cmd->add_option("--batch", o->batch, "JSON lines {\"id\", \"story\", \"scene\", \"seed\"}: one generation per line");
    cmd->add_option("--out-dir", o->out_dir, "batch mode: where ID.bvh, ID.glb and ID.report.json go");
    cmd->add_option("--shard", o->shard, "batch mode: I/N runs only the lines whose 0-based index modulo N is I");
    return {cmd, [o]() {
        if (!o->batch.empty()) return run_batch(*o);
        if (!o->out_dir.empty() || !o->shard.empty()) throw s2m::error("--out-dir", "--out-dir and --shard need --batch");
        if (!o->story.empty() && !o->schedule.empty()) throw s2m::error("--schedule", "give --story or --schedule, not both");
        const std::filesystem::path bvh(o->out);
        if (bvh.extension() != ".bvh" && bvh.extension() != ".BVH")
            throw s2m::error("--out", "expected a .bvh file, found '" + o->out + "'");
        std::optional<std::filesystem::path> glb, report;
        if (!o->no_gltf) glb = o->gltf.empty() ? with_suffix(bvh, ".glb") : std::filesystem::path(o->gltf);
        if (!o->no_report) report = o->report.empty() ? with_suffix(bvh, ".report.json") : std::filesystem::path(o->report);
        generator gen(*o);
        std::optional<std::string> story, schedule_text;
        std::string story_name = "story", schedule_name;
        if (!o->schedule.empty()) {
            schedule_name = o->schedule == "-" ? "<stdin>" : o->schedule;
            schedule_text = read_input(o->schedule);
        } else if (!o->story.empty()) {
            story_name = o->story == "-" ? "<stdin>" : o->story;
            story = read_input(o->story);
        } else {
            story_name = "the built-in story";
            story = std::string(schedule::default_story);
        }
        const bool bar = !o->quiet && ::isatty(::fileno(stderr));
        const std::optional<std::string> scene_path = o->scene.empty() ? std::nullopt : std::optional(o->scene);
        gen.run(story, story_name, schedule_text, schedule_name, scene_path, o->seed, bvh, glb, report, bar, "generate");
        return 0;
    }};
}

}  // namespace s2m::cli
