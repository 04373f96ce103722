// One retrieval step on the committed default database (issue 6): choosing the candidates of an action
// text, and the motion-matching search over them; the index build a new candidate set pays once; and
// the search with a brute-force scan as the peer. Data: data/default.s2mdb (384 clips, 65,172 frames,
// 45 features) and data/lexicon.s2mlex, read from the source tree. Every benchmark runs 5 repetitions
// and reports their mean, median, stddev and cv; the README quotes the medians. After the run the
// program prints the ratios of the medians (stderr), so peer and subject come from the same run.
//
// Candidates (what `select_candidates(db, matcher.top_k(text, 16))` costs), one text per iteration,
// cycling through the ten action texts below:
//   BM_Candidates           encode the text (lexical_encoder) + score all 384 clips + top-K1 (16) +
//                           outlier removal (candidates.hpp)
//   BM_Candidates_Encode    the text's encoding alone (as text_matcher::scores does it: a fresh
//                           16,384-float vector)
//   BM_Candidates_Score     cosines against the clips' content and style texts + top-K1 of an
//                           already encoded text
//   BM_Candidates_Outliers  the outlier removal of an already ranked top-K1
//
// Motion-matching search, on two candidate sets (the argument): /0 the candidates of "walk slowly"
// (15 clips), /1 the forward locomotion clips `s2m follow` searches (144 clips, follow.hpp). The
// target is a straight line at 1.2 m/s from the origin, facing +Z.
//   BM_Advance_EveryFrame   motion_matcher::advance() with search_interval = 1, so every frame searches:
//                           the search plus the frame's own work (root motion, inertialisation, foot lock)
//   BM_Advance_NoSearch     advance() with search_interval = 10^9 (searches only where a clip ends):
//                           the frame's own work; EveryFrame - NoSearch is the search inside the matcher
//   BM_Search_BoxTree       one search as motion_matcher::search does it, reproduced here: the query
//                           (current pose features + the target's future trajectory, with the dynamic
//                           target's error removal), the k = 3 x 8 nearest candidate frames not within
//                           20 frames of the playing one (match::box_tree, the matcher's own index over
//                           the same gathered rows and weights), and the choice (best frame of the first
//                           K2 distinct clips, the switch margin against carrying on, the seeded draw)
//   BM_Search_BruteForce    the same with match::brute_force over the same rows: the peer
// The searches replay 300 recorded matcher states (10 s of following the line with search_interval 1).
// While recording, the reproduced box-tree search is checked against what the matcher chose
// (`disagreements`, 0 expected) and brute force against the box tree (`mismatches`: states whose
// k nearest differ, 0 expected: both are exact).
//
// The retrieval step and the index build:
//   BM_RetrievalStep        candidates of the next text + set_candidates (its index already built) +
//                           one advance(), which searches (set_candidates forces it): the figure of the
//                           issue, per action
//   BM_SetCandidates        set_candidates() of a set the matcher has not indexed yet: gathering the
//                           candidate clips' frames (all but the last horizon + 1 of each clip) and
//                           building the box tree; each new action pays it once. A fresh matcher per
//                           iteration, made outside the timing; 50 iterations (5 per text)
//   BM_SetCandidates_BruteForcePeer  what a brute-force matcher would pay instead: the gathering only
//
//   scripts/bench.sh bench_retrieve   (build/bench/bench_retrieve --benchmark_min_time=0.5)
#include <s2m/db/database_file.hpp>
#include <s2m/match/box_tree.hpp>
#include <s2m/match/brute_force.hpp>
#include <s2m/retrieve/candidates.hpp>
#include <s2m/retrieve/follow.hpp>
#include <s2m/retrieve/motion_matcher.hpp>
#include <s2m/retrieve/text_match.hpp>
#include <s2m/text/lexical_encoder.hpp>
#include <s2m/text/lexicon.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <unistd.h>
#include <utility>
#include <vector>

namespace {

using namespace s2m;

// --- Data -----------------------------------------------------------------------------------------

constexpr std::array<std::string_view, 10> action_texts{
    "walk slowly", "dance happily",  "bow",           "wave goodbye with both hands", "run",
    "a tired old man walks", "kick the ball", "walk backwards", "raise both hands",  "punch"};
constexpr std::size_t k1 = 16;

struct retrieval_data {
    motion_database db;
    lexicon lex;
    lexical_encoder enc;
    text_matcher<lexical_encoder> matcher;
    std::vector<candidate_set> candidates;   // per action text
    retrieval_data()
        : db(load_database_file(std::filesystem::path(S2M_SOURCE_DIR) / "data" / "default.s2mdb")),
          lex(lexicon::load(std::filesystem::path(S2M_SOURCE_DIR) / "data" / "lexicon.s2mlex")),
          enc(lex),
          matcher(enc, db) {
        for (auto t : action_texts) {
            candidates.push_back(select_candidates(db, matcher.top_k(t, k1)));
            if (!candidates.back().matched) {
                std::fprintf(stderr, "bench_retrieve: \"%.*s\" matched nothing\n", int(t.size()), t.data());
                std::exit(2);
            }
        }
    }
};

const retrieval_data& data() {
    static const retrieval_data d;
    return d;
}

/// A straight line from the origin along +Z at 1.2 m/s (a walk), facing +Z.
struct line_target {
    double speed = 1.2;
    target_sample operator()(double t) const { return {vec2d(0, speed * t), vec2d(0, 1)}; }
};

// --- The matcher's search, reproduced (motion_matcher.hpp: build_index, build_query, search) -------

/// The matcher's per-dimension weights for its default options: lower body 1, upper body 0.5,
/// trajectory 3.
std::vector<float> matcher_weights(const motion_database& db) {
    std::vector<float> w(db.feature_dimension());
    for (std::size_t k = 0; k < w.size(); ++k) {
        const auto& name = db.layout.groups[db.layout.group_of(k)].name;
        w[k] = name == "upper_body" ? 0.5f : name == "trajectory" ? 3.0f : 1.0f;
    }
    return w;
}

/// What set_candidates indexes: the sorted distinct clips' frames, all but the last horizon + 1 of
/// each clip, and their normalised feature rows.
struct gathered_rows {
    std::vector<std::uint32_t> frames;
    std::vector<float> rows;
};
gathered_rows gather(const motion_database& db, std::span<const std::uint32_t> clips) {
    std::vector<std::uint32_t> key(clips.begin(), clips.end());
    std::sort(key.begin(), key.end());
    key.erase(std::unique(key.begin(), key.end()), key.end());
    gathered_rows g;
    const std::size_t d = db.feature_dimension();
    const std::uint32_t tail = db.layout.horizon() + 1;
    for (auto c : key) {
        const auto& info = db.clips[c];
        const std::uint32_t end = info.frame_count > tail ? info.end_frame() - tail : info.first_frame;
        for (std::uint32_t f = info.first_frame; f < end; ++f) g.frames.push_back(f);
    }
    g.rows.resize(g.frames.size() * d);
    for (std::size_t i = 0; i < g.frames.size(); ++i) {
        const auto row = db.normalized_row(g.frames[i]);
        std::copy(row.begin(), row.end(), g.rows.begin() + std::ptrdiff_t(i * d));
    }
    return g;
}

/// The matcher's state when it searches (after start(): not seeded).
struct search_state {
    std::uint32_t current = 0;        // the playing database frame
    character_frame<double> world;    // where the character is
    double time = 0;
};

/// One candidate set with both indices over the same gathered rows, and recorded states to replay.
struct search_set {
    std::vector<std::uint32_t> clips;
    gathered_rows g;
    std::vector<float> weights;
    match::box_tree<> tree;
    match::brute_force<> brute;
    std::vector<search_state> trace;
    double disagreements = 0, mismatches = 0;
};

struct searcher {
    const motion_database& db;
    const search_set& set;
    matching_options opt;   // the defaults (search_interval aside, which a single search ignores)
    double dt;
    std::vector<float> query;
    match::knn_result result;
    std::mt19937_64 rng{0};   // the matcher's seed: the same draws when replayed in order

    searcher(const motion_database& d, const search_set& s)
        : db(d), set(s), dt(d.clips.front().frame_time), query(d.feature_dimension()) {
        set.tree.prepare(result, opt.top_k * 8);
    }

    template <class Target> void build_query(const search_state& s, const Target& target) {
        const auto& nz = db.normalizer;
        const std::span<const float> pose_row = db.normalized_row(s.current);
        const vec2d err = target(s.time).position - s.world.position;
        std::size_t o = 0;
        for (const auto& g : db.layout.groups)
            for (const auto& t : g.terms) {
                if (t.kind == feature_term_kind::joint_position || t.kind == feature_term_kind::joint_velocity ||
                    t.kind == feature_term_kind::learned_code) {
                    for (std::size_t k = 0; k < t.dimension(); ++k, ++o) query[o] = pose_row[o];
                    continue;
                }
                const double tau = double(t.index) * dt;
                const target_sample ts = target(s.time + tau);
                vec2d v;
                if (t.kind == feature_term_kind::future_position) {
                    const double keep = std::clamp(1.0 - tau / std::max(opt.correction_seconds, 1e-6), 0.0, 1.0);
                    v = s.world.ground_to_local(ts.position - err * keep);
                } else {
                    v = s.world.ground_direction_to_local(ts.facing);
                }
                for (int k = 0; k < 2; ++k, ++o) query[o] = (float(v[k]) - nz.mean[o]) * nz.scale[o];
            }
    }

    float distance2(std::span<const float> row) const noexcept {
        float s = 0;
        for (std::size_t k = 0; k < row.size(); ++k) {
            const float d = row[k] - query[k];
            s += set.weights[k] * d * d;
        }
        return s;
    }

    /// The query's k nearest candidate rows (into `result`), outside the exclusion radius.
    template <class Index> void nearest(const Index& index, std::uint32_t playing) {
        const std::uint32_t radius = opt.exclude_radius;
        const auto& frames = set.g.frames;
        auto excluded = [&](std::uint32_t i) {
            const std::uint32_t f = frames[i];
            return (f > playing ? f - playing : playing - f) <= radius;
        };
        index.knn(query, opt.top_k * 8, result, excluded);
    }

    /// The frame to jump to, or nothing when carrying on is at least as good.
    template <class Index, class Target>
    std::optional<std::uint32_t> search(const Index& index, const search_state& s, const Target& target) {
        build_query(s, target);
        nearest(index, s.current);
        if (result.empty()) return std::nullopt;
        const auto& frames = set.g.frames;
        std::size_t picks[64];
        std::size_t n_picks = 0;
        for (std::size_t i = 0; i < result.size() && n_picks < std::min<std::size_t>(opt.top_k, 64); ++i) {
            const auto c = db.clip_of(frames[result[i].index]);
            bool seen = false;
            for (std::size_t p = 0; p < n_picks; ++p) seen |= db.clip_of(frames[result[picks[p]].index]) == c;
            if (!seen) picks[n_picks++] = i;
        }
        const std::uint32_t next = s.current + 1;
        if (next < db.clips[db.clip_of(s.current)].end_frame() && std::binary_search(frames.begin(), frames.end(), next)) {
            const float bar = distance2(db.normalized_row(next)) * float(1.0 - opt.switch_margin);
            while (n_picks > 0 && result[picks[n_picks - 1]].distance2 >= bar) --n_picks;
            if (n_picks == 0) return std::nullopt;
        }
        const std::size_t chosen = picks[n_picks > 1 ? std::uniform_int_distribution<std::size_t>(0, n_picks - 1)(rng) : 0];
        return frames[result[chosen].index];
    }
};

constexpr std::size_t trace_frames = 300;

std::vector<std::uint32_t> search_set_clips(int which) {
    if (which == 0) return data().candidates[0].clips;   // "walk slowly"
    return locomotion_clips(data().db);
}

/// Indexes the set, then follows the line for trace_frames with search_interval 1, recording the
/// state before each advance() and checking the reproduced search against the matcher's choice.
std::unique_ptr<search_set> make_search_set(int which) {
    const auto& db = data().db;
    auto s = std::make_unique<search_set>();
    s->clips = search_set_clips(which);
    s->g = gather(db, s->clips);
    s->weights = matcher_weights(db);
    const std::size_t d = db.feature_dimension();
    s->tree = match::box_tree<>(match::dense_points<>(s->g.rows, d), s->weights);
    s->brute = match::brute_force<>(match::dense_points<>(s->g.rows, d), s->weights);

    matching_options o;
    o.search_interval = 1;
    motion_matcher mm(db, o);
    mm.set_candidates(s->clips);
    mm.start(resting_frame(db, s->clips), character_frame<double>{});
    const line_target line;
    searcher mine(db, *s), brute(db, *s);
    pose<double> p(db.joint_count());
    for (std::size_t i = 0; i < trace_frames; ++i) {
        const search_state st{mm.current_info().db_frame, mm.character(), mm.time()};
        const auto pick = mine.search(s->tree, st, line);
        // The brute-force scan must find the same neighbours.
        brute.build_query(st, line);
        brute.nearest(s->brute, st.current);
        bool same = brute.result.size() == mine.result.size();
        for (std::size_t k = 0; same && k < mine.result.size(); ++k) same = brute.result[k].index == mine.result[k].index;
        s->mismatches += !same;
        const auto& info = mm.advance(line, p);
        s->disagreements += pick ? !(info.jumped && info.db_frame == *pick) : info.jumped;
        s->trace.push_back(st);
    }
    return s;
}

const search_set& searched(int which) {
    static std::map<int, std::unique_ptr<search_set>> sets;
    auto& s = sets[which];
    if (!s) s = make_search_set(which);
    return *s;
}

void search_counters(benchmark::State& state, const search_set& s) {
    state.counters["clips"] = double(s.clips.size());
    state.counters["rows"] = double(s.g.frames.size());
    state.counters["disagreements"] = s.disagreements;
    state.counters["mismatches"] = s.mismatches;
}

// --- Candidates -----------------------------------------------------------------------------------

void BM_Candidates(benchmark::State& state) {
    const auto& d = data();
    std::size_t i = 0, kept = 0, outliers = 0;
    for (auto _ : state) {
        const candidate_set c = select_candidates(d.db, d.matcher.top_k(action_texts[i], k1));
        benchmark::DoNotOptimize(c.clips.data());
        kept += c.clips.size(), outliers += c.outliers.size();
        i = (i + 1) % action_texts.size();
    }
    state.counters["texts"] = double(action_texts.size());
    state.counters["clips"] = double(d.matcher.clip_count());
    state.counters["kept"] = double(kept) / double(state.iterations());
    state.counters["outliers"] = double(outliers) / double(state.iterations());
}

void BM_Candidates_Encode(benchmark::State& state) {
    const auto& d = data();
    std::size_t i = 0;
    for (auto _ : state) {
        std::vector<float> v(d.enc.dimension(), 0.0f);
        d.enc.encode(action_texts[i], std::span<float>(v));
        benchmark::DoNotOptimize(v.data());
        i = (i + 1) % action_texts.size();
    }
    state.counters["dimension"] = double(d.enc.dimension());
}

void BM_Candidates_Score(benchmark::State& state) {
    const auto& d = data();
    std::vector<std::vector<float>> encoded;
    for (auto t : action_texts) {
        encoded.emplace_back(d.enc.dimension(), 0.0f);
        d.enc.encode(t, std::span<float>(encoded.back()));
    }
    std::vector<float> scores(d.matcher.clip_count());
    std::size_t i = 0;
    for (auto _ : state) {
        d.matcher.scores_of_embedding(encoded[i], scores);
        const auto top = top_k(scores, k1);
        benchmark::DoNotOptimize(top.data());
        i = (i + 1) % action_texts.size();
    }
}

void BM_Candidates_Outliers(benchmark::State& state) {
    const auto& d = data();
    std::vector<std::vector<clip_similarity>> ranked;
    for (auto t : action_texts) ranked.push_back(d.matcher.top_k(t, k1));
    std::size_t i = 0;
    for (auto _ : state) {
        const candidate_set c = select_candidates(d.db, ranked[i]);
        benchmark::DoNotOptimize(c.clips.data());
        i = (i + 1) % action_texts.size();
    }
}

// --- Search ---------------------------------------------------------------------------------------

void advance(benchmark::State& state, std::uint32_t search_interval) {
    const auto& db = data().db;
    const auto clips = search_set_clips(int(state.range(0)));
    matching_options o;
    o.search_interval = search_interval;
    motion_matcher mm(db, o);
    mm.set_candidates(clips);
    mm.start(resting_frame(db, clips), character_frame<double>{});
    const line_target line;
    pose<double> p(db.joint_count());
    std::size_t jumps = 0;
    for (auto _ : state) {
        const auto& info = mm.advance(line, p);
        jumps += info.jumped;
        benchmark::DoNotOptimize(p.rotations.data());
    }
    state.counters["jumps_per_frame"] = double(jumps) / double(state.iterations());
    search_counters(state, searched(int(state.range(0))));
}
void BM_Advance_EveryFrame(benchmark::State& state) { advance(state, 1); }
void BM_Advance_NoSearch(benchmark::State& state) { advance(state, 1'000'000'000); }

template <class Index> void replay(benchmark::State& state, const search_set& s, const Index& index) {
    searcher sr(data().db, s);
    const line_target line;
    std::size_t i = 0;
    for (auto _ : state) {
        const auto pick = sr.search(index, s.trace[i], line);
        benchmark::DoNotOptimize(pick);
        i = (i + 1) % s.trace.size();
    }
    search_counters(state, s);
}
void BM_Search_BoxTree(benchmark::State& state) {
    const auto& s = searched(int(state.range(0)));
    replay(state, s, s.tree);
}
void BM_Search_BruteForce(benchmark::State& state) {
    const auto& s = searched(int(state.range(0)));
    replay(state, s, s.brute);
}

// --- The retrieval step and the index build ---------------------------------------------------------

void BM_RetrievalStep(benchmark::State& state) {
    const auto& d = data();
    motion_matcher mm(d.db);
    for (const auto& c : d.candidates) mm.set_candidates(c.clips);   // each set indexed once, beforehand
    mm.set_candidates(d.candidates[0].clips);
    mm.start(resting_frame(d.db, d.candidates[0].clips), character_frame<double>{});
    const line_target line;
    pose<double> p(d.db.joint_count());
    std::size_t i = 0;
    for (auto _ : state) {
        const candidate_set c = select_candidates(d.db, d.matcher.top_k(action_texts[i], k1));
        mm.set_candidates(c.clips);            // a new action: the next advance() searches
        const auto& info = mm.advance(line, p);
        benchmark::DoNotOptimize(info.db_frame);
        i = (i + 1) % action_texts.size();
    }
    state.counters["texts"] = double(action_texts.size());
}

void BM_SetCandidates(benchmark::State& state) {
    const auto& d = data();
    std::vector<std::size_t> rows_of;
    for (const auto& c : d.candidates) rows_of.push_back(gather(d.db, c.clips).frames.size());
    std::optional<motion_matcher> mm;
    std::size_t i = 0, rows = 0;
    for (auto _ : state) {
        state.PauseTiming();
        mm.emplace(d.db);   // a matcher that has indexed nothing yet
        state.ResumeTiming();
        mm->set_candidates(d.candidates[i].clips);
        rows += rows_of[i];
        i = (i + 1) % action_texts.size();
    }
    state.counters["rows"] = double(rows) / double(state.iterations());
}

void BM_SetCandidates_BruteForcePeer(benchmark::State& state) {
    const auto& d = data();
    const auto w = matcher_weights(d.db);
    std::size_t i = 0, rows = 0;
    for (auto _ : state) {
        const gathered_rows g = gather(d.db, d.candidates[i].clips);
        const match::brute_force<> bf(match::dense_points<>(g.rows, d.db.feature_dimension()), w);
        benchmark::DoNotOptimize(bf.size());
        rows += g.frames.size();
        i = (i + 1) % action_texts.size();
    }
    state.counters["rows"] = double(rows) / double(state.iterations());
}

// --- Ratios of the medians, printed after the run -----------------------------------------------------

class ratio_reporter : public benchmark::BenchmarkReporter {
public:
    explicit ratio_reporter(std::unique_ptr<benchmark::BenchmarkReporter> inner) : inner_(std::move(inner)) {}
    bool ReportContext(const Context& c) override { return inner_->ReportContext(c); }
    void ReportRuns(const std::vector<Run>& runs) override {
        for (const auto& r : runs)
            if (r.run_type == Run::RT_Aggregate && r.aggregate_name == "median" && !r.error_occurred) {
                std::string name = r.run_name.function_name;
                if (!r.run_name.args.empty()) name += "/" + r.run_name.args;
                const double to_us = 1e6 / benchmark::GetTimeUnitMultiplier(r.time_unit);
                medians_[name] = {r.GetAdjustedRealTime() * to_us, r.GetAdjustedCPUTime() * to_us};
            }
        inner_->ReportRuns(runs);
    }
    void Finalize() override {
        inner_->Finalize();
        std::fprintf(stderr, "\nmedians of this run, real time (CPU time), microseconds:\n");
        auto ratio = [&](const char* what, const std::string& a, const std::string& b, const char* relation) {
            const auto ia = medians_.find(a), ib = medians_.find(b);
            if (ia == medians_.end() || ib == medians_.end()) return;
            const auto [ar, ac] = ia->second;
            const auto [br, bc] = ib->second;
            std::fprintf(stderr, "  %s: %.1f (%.1f) vs %.1f (%.1f): %.2fx (%.2fx) %s\n", what, ar, ac, br, bc, br / ar, bc / ac,
                         relation);
        };
        auto difference = [&](const char* what, const std::string& a, const std::string& b) {
            const auto ia = medians_.find(a), ib = medians_.find(b);
            if (ia == medians_.end() || ib == medians_.end()) return;
            std::fprintf(stderr, "  %s: %.1f (%.1f)\n", what, ia->second.first - ib->second.first,
                         ia->second.second - ib->second.second);
        };
        for (const std::string set : {"0", "1"}) {
            ratio(("search, set " + set + ": box tree vs brute force").c_str(), "BM_Search_BoxTree/" + set,
                  "BM_Search_BruteForce/" + set, "faster");
            difference(("search inside advance(), set " + set + " (EveryFrame - NoSearch)").c_str(),
                       "BM_Advance_EveryFrame/" + set, "BM_Advance_NoSearch/" + set);
        }
        ratio("new candidate set: gathering alone (brute-force peer) vs set_candidates", "BM_SetCandidates_BruteForcePeer",
              "BM_SetCandidates", "cheaper");
        const auto step = medians_.find("BM_RetrievalStep"), cand = medians_.find("BM_Candidates");
        if (step != medians_.end() && cand != medians_.end())
            std::fprintf(stderr, "  retrieval step %.1f (%.1f), of which candidates %.1f (%.1f): %.0f%% (%.0f%%)\n",
                         step->second.first, step->second.second, cand->second.first, cand->second.second,
                         100 * cand->second.first / step->second.first, 100 * cand->second.second / step->second.second);
    }

private:
    std::unique_ptr<benchmark::BenchmarkReporter> inner_;
    std::map<std::string, std::pair<double, double>> medians_;   // real, CPU
};

}  // namespace

#define S2M_MEDIAN_OF_5 ->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true)
BENCHMARK(BM_Candidates) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Candidates_Encode) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Candidates_Score) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Candidates_Outliers) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Advance_EveryFrame)->Arg(0)->Arg(1) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Advance_NoSearch)->Arg(0)->Arg(1) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Search_BoxTree)->Arg(0)->Arg(1) S2M_MEDIAN_OF_5;
BENCHMARK(BM_Search_BruteForce)->Arg(0)->Arg(1) S2M_MEDIAN_OF_5;
BENCHMARK(BM_RetrievalStep) S2M_MEDIAN_OF_5;
BENCHMARK(BM_SetCandidates)->Iterations(50) S2M_MEDIAN_OF_5;
BENCHMARK(BM_SetCandidates_BruteForcePeer) S2M_MEDIAN_OF_5;

int main(int argc, char** argv) {
    // The display format: JSON when asked for, else the console table (CSV is deprecated in 1.7).
    std::string format = "console";
    for (int i = 1; i < argc; ++i)
        if (std::strncmp(argv[i], "--benchmark_format=", 19) == 0) format = argv[i] + 19;
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    std::unique_ptr<benchmark::BenchmarkReporter> inner;
    if (format == "json") inner = std::make_unique<benchmark::JSONReporter>();
    else inner = std::make_unique<benchmark::ConsoleReporter>(isatty(STDOUT_FILENO) ? benchmark::ConsoleReporter::OO_Color
                                                                                    : benchmark::ConsoleReporter::OO_None);
    ratio_reporter reporter(std::move(inner));
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    return 0;
}
