#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_builder.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/db/frame_filter.hpp>
#include <s2m/io/bvh.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <set>

using namespace s2m;

namespace {
// A small Bandai-named take: Hips walking forward with a swinging leg.
bvh::document synthetic_take(double phase, std::size_t frames = 40) {
    bvh::document d;
    skeleton& s = d.skel;
    const int hips = int(s.add_joint("Hips", -1, vec3d(0, 0.9, 0)));
    s.add_joint("Head", hips, vec3d(0, 0.6, 0));
    s.add_joint("Hand_L", hips, vec3d(0.4, 0.1, 0));
    s.add_joint("Hand_R", hips, vec3d(-0.4, 0.1, 0));
    const int fl = int(s.add_joint("Foot_L", hips, vec3d(0.1, -0.8, 0)));
    s.add_joint("Toes_L", fl, vec3d(0, -0.06, 0.1));
    const int fr = int(s.add_joint("Foot_R", hips, vec3d(-0.1, -0.8, 0)));
    s.add_joint("Toes_R", fr, vec3d(0, -0.06, 0.1));
    d.motion.frame_time = 1.0 / 30;
    d.motion.resize(frames, s.size());
    for (std::size_t f = 0; f < frames; ++f) {
        auto t = d.motion.translations_at(f);
        auto r = d.motion.rotations_at(f);
        for (std::size_t j = 0; j < s.size(); ++j) t[j] = s.offsets[j];
        t[0] = vec3d(0.1 * phase, 0.9, 1.2 * double(f) / 30.0);
        r[0] = axis_rotation(axis::y, 0.3 * phase);
        r[4] = axis_rotation(axis::x, 0.4 * std::sin(phase + double(f) * 0.3));
        r[6] = axis_rotation(axis::x, -0.4 * std::sin(phase + double(f) * 0.3));
    }
    d.channels = bvh::default_channels(s);
    return d;
}

motion_database small_database() {
    database_builder b;
    for (int i = 0; i < 3; ++i) {
        auto take = synthetic_take(i, 40 + std::size_t(i) * 5);
        take.motion.name = "take" + std::to_string(i);
        b.add(take, {"walk", i == 2 ? "happy" : "normal", "walk"}, "take" + std::to_string(i) + ".bvh");
    }
    return b.finish("synthetic test data");
}
}  // namespace

TEST_CASE("Bandai file names give content, style, a description and the split") {
    const auto l = bandai::labels_from_name("dataset-1_walk-back_not-confident_002");
    REQUIRE(l);
    CHECK(l->content == "walk-back");
    CHECK(l->style == "not-confident");
    CHECK(l->text == "walk backwards; style: not confident, timid");
    CHECK(bandai::labels_from_name("dataset-2_wave-left-hand_elderly_017")->text.find("wave the left hand") == 0);
    CHECK_FALSE(bandai::labels_from_name("131_01"));
    CHECK_FALSE(bandai::labels_from_name("dataset-1_fly_normal_001"));
    CHECK_FALSE(bandai::labels_from_name("dataset-1_walk_sleepy_001"));
    CHECK(bandai::split_of("dataset-2_run_active_030") == bandai::split::test_repeat);
    CHECK(bandai::split_of("dataset-2_run_active_031") == bandai::split::train);
    CHECK(bandai::split_of("dataset-1_run_active_002") == bandai::split::test_repeat);
    CHECK(bandai::split_of("dataset-1_run_active_010") == bandai::split::train);
    CHECK(bandai::split_of("dataset-2_run_youthful_031") == bandai::split::test_unseen_style);
    CHECK(bandai::split_of("dataset-1_dance-short_musical_001") == bandai::split::test_unseen_style);
    CHECK_FALSE(bandai::split_of("131_01"));
}

TEST_CASE("the builder concatenates clips and keeps only animated translations") {
    const motion_database db = small_database();
    REQUIRE(db.clips.size() == 3);
    CHECK(db.frame_count() == 40 + 45 + 50);
    CHECK(db.clips[1].first_frame == 40);
    CHECK(db.clips[2].end_frame() == 135);
    CHECK(db.clip_of(0) == 0);
    CHECK(db.clip_of(39) == 0);
    CHECK(db.clip_of(40) == 1);
    CHECK(db.clip_of(134) == 2);
    CHECK(db.translated_joints == std::vector<std::uint32_t>{0});
    CHECK(db.translations.size() == db.frame_count());
    CHECK(db.normalized.size() == db.frame_count() * 45);
    CHECK(db.feature_dimension() == 45);
    CHECK(db.clips[2].labels.style == "happy");
    CHECK(db.clips[0].fps() == 30.0);
    // A frame's pose is the take's.
    const auto take = synthetic_take(1, 45);
    pose<double> p;
    db.pose_at(40 + 7, p);
    for (std::size_t j = 0; j < db.joint_count(); ++j) {
        CHECK(p.rotations[j].angularDistance(take.motion.frame(7).rotations[j]) < 1e-6);
        CHECK((p.translations[j] - take.motion.frame(7).translations[j]).norm() < 1e-6);
    }
}

TEST_CASE("the builder rejects takes of another skeleton, with the take's name") {
    database_builder b;
    b.add(synthetic_take(0), {"walk", "normal", ""}, "a.bvh");
    auto renamed = synthetic_take(0);
    renamed.skel.names[1] = "Skull";
    CHECK_THROWS_WITH_AS(b.add(renamed, {}, "b.bvh"), doctest::Contains("b.bvh: its skeleton differs"), s2m::error);
    auto longer = synthetic_take(0);
    longer.skel.offsets[1] *= 1.5;
    for (std::size_t f = 0; f < longer.motion.frame_count(); ++f) longer.motion.translations_at(f)[1] = longer.skel.offsets[1];
    CHECK_THROWS_WITH_AS(b.add(longer, {}, "c.bvh"), doctest::Contains("c.bvh: joint 'Head' has another bone length"), s2m::error);
    auto moving = synthetic_take(0);
    moving.motion.translations_at(3)[2].x() += 0.05;
    CHECK_THROWS_WITH_AS(b.add(moving, {}, "d.bvh"), doctest::Contains("d.bvh: joint 'Hand_L' is translated at frame 3"), s2m::error);
    CHECK(b.clip_count() == 1);  // rejected takes left nothing behind
    CHECK_THROWS_AS(database_builder().finish(), s2m::error);
}

TEST_CASE("database files round-trip: quantised rotations move joints by under 0.5 mm") {
    const motion_database db = small_database();
    const std::string bytes = serialize_database(db);
    const motion_database back = load_database(bytes, "db.s2mdb");
    CHECK(back.skel.names == db.skel.names);
    CHECK(back.skel.parents == db.skel.parents);
    CHECK(back.clips.size() == db.clips.size());
    CHECK(back.clips[1].name == "take1");
    CHECK(back.clips[2].labels.style == "happy");
    CHECK(back.layout == db.layout);
    CHECK(back.translated_joints == db.translated_joints);
    CHECK(back.provenance == "synthetic test data");
    REQUIRE(back.frame_count() == db.frame_count());
    double worst = 0;
    pose<double> a, b;
    std::vector<quatd> ra(db.joint_count()), rb(db.joint_count());
    std::vector<vec3d> pa(db.joint_count()), pb(db.joint_count());
    for (std::size_t f = 0; f < db.frame_count(); ++f) {
        db.pose_at(f, a);
        back.pose_at(f, b);
        forward_kinematics<double>(db.skel, a, ra, pa);
        forward_kinematics<double>(back.skel, b, rb, pb);
        for (std::size_t j = 0; j < pa.size(); ++j) worst = std::max(worst, (pa[j] - pb[j]).norm());
    }
    CHECK(worst < 5e-4);
    for (std::size_t i = 0; i < db.normalized.size(); ++i)
        REQUIRE(back.normalized[i] == doctest::Approx(db.normalized[i]).epsilon(1e-3).scale(1));
    CHECK(serialize_database(back).size() == bytes.size());
}

TEST_CASE("smallest-three rotation encoding is within 1.5e-4 rad for random rotations") {
    std::mt19937 rng(9);
    std::normal_distribution<float> n(0, 1);
    float worst = 0;
    for (int i = 0; i < 20000; ++i) {
        const quatf q = quatf(n(rng), n(rng), n(rng), n(rng)).normalized();
        const quatf d = db_format::decode_rotation(db_format::encode_rotation(q));
        worst = std::max(worst, q.angularDistance(d));
    }
    CHECK(worst < 1.5e-4f);
}

TEST_CASE("corrupt, truncated and foreign database files are errors naming the byte offset") {
    const std::string bytes = serialize_database(small_database());
    auto err = [](const std::string& b) -> std::string {
        try {
            (void)load_database(b, "db.s2mdb");
        } catch (const s2m::error& e) {
            return e.what();
        }
        return "no error";
    };
    CHECK(err("") == "db.s2mdb@0: not a story2motion database (no S2MDB header)");
    CHECK(err("HIERARCHY\nROOT Hips\n{ this is a BVH file, not a database }") == "db.s2mdb@0: not a story2motion database (bad magic)");
    CHECK(err(bytes.substr(0, 20)) == "db.s2mdb@20: truncated header (20 of 32 bytes)");
    CHECK(err(bytes.substr(0, bytes.size() - 100)).find("db.s2mdb@" + std::to_string(bytes.size() - 100) + ": truncated") == 0);
    CHECK(err(bytes + "xx").find("trailing data") != std::string::npos);
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    CHECK(err(flipped) == "db.s2mdb@24: checksum mismatch (the file is corrupt)");
    std::string v2 = bytes;
    v2[8] = 2;
    CHECK(err(v2) == "db.s2mdb@8: unsupported database version 2 (this build reads version 1)");
    // Every truncation fails cleanly.
    for (std::size_t n = 0; n < bytes.size(); n += 97) CHECK(err(bytes.substr(0, n)).rfind("db.s2mdb@", 0) == 0);
}

TEST_CASE("a valid checksum over inconsistent metadata is still an error with the field") {
    // Re-serialise with a broken META: the clips do not cover frame_count.
    motion_database db = small_database();
    db.clips.pop_back();
    const std::string bytes = serialize_database(db);
    try {
        (void)load_database(bytes, "db.s2mdb");
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(std::string(e.what()).find("META /clips: cover 85 frames, not frame_count 135") != std::string::npos);
        CHECK(e.where().rfind("db.s2mdb@", 0) == 0);
    }
}

TEST_CASE("the default database loads and covers all 24 contents and 19 styles of the Bandai data") {
    const auto path = test::repo_data("default.s2mdb");
    REQUIRE(std::filesystem::exists(path));
    const motion_database db = load_database_file(path);
    std::set<std::string> contents, styles;
    for (const auto& c : db.clips) contents.insert(c.labels.content), styles.insert(c.labels.style);
    CHECK(contents.size() == 24);
    CHECK(styles.size() == 19);
    CHECK(db.joint_count() == 22);
    CHECK(db.feature_dimension() == 45);
    CHECK(db.frame_count() > 60000);
    CHECK(db.provenance.find("CC BY-NC 4.0") != std::string::npos);
    for (const auto& c : db.clips) REQUIRE(c.fps() == 30.0);
}

TEST_CASE("frame_filter excludes clip ends and a window around the current frame") {
    const motion_database db = small_database();  // clips of 40, 45, 50 frames
    frame_filter f(db, 10);
    CHECK_FALSE(f(0));
    CHECK_FALSE(f(29));
    CHECK(f(30));
    CHECK(f(39));
    CHECK_FALSE(f(40));
    CHECK(f(84));
    CHECK(f(134));
    CHECK(f.excluded_count() == 30);
    f.set_current(60, 3);
    CHECK(f(57));
    CHECK(f(63));
    CHECK_FALSE(f(56));
    CHECK_FALSE(f(64));
    f.clear_current();
    CHECK_FALSE(f(60));
    CHECK(frame_filter(db).excluded_count() == 90);  // the default layout looks 30 frames ahead
}

namespace {
// A learned encoder for the synthetic takes: the Hips and Head now and 5 frames ago -> 3 values.
std::shared_ptr<const pose_window_encoder> tiny_encoder() {
    std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<float>>> t;
    std::vector<float> w(3 * 12);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = float(std::sin(double(i) * 1.7)) * 0.5f;
    t["input_mean"] = {{12}, std::vector<float>(12, 0.1f)};
    t["input_std"] = {{12}, std::vector<float>(12, 0.5f)};
    t["encoder.0.weight"] = {{3, 12}, w};
    t["encoder.0.bias"] = {{3}, {0.1f, -0.2f, 0.3f}};
    const std::string bytes = nn::write_safetensors(
        t, {{"format", "s2m-pose-window-encoder-1"}, {"offsets", "[-5, 0]"}, {"joints", "[\"Hips\", \"Head\"]"}});
    return std::make_shared<const pose_window_encoder>(pose_window_encoder::parse(bytes, "tiny.safetensors"));
}

motion_database learned_database() {
    database_settings s;
    s.learned_encoder = tiny_encoder();
    s.learned_weight = 0.5f;
    database_builder b(s);
    for (int i = 0; i < 2; ++i) b.add(synthetic_take(i, 30), {"walk", "normal", "walk"}, "take" + std::to_string(i) + ".bvh");
    return b.finish("synthetic test data");
}
}  // namespace

TEST_CASE("a learned encoder adds a learned group whose codes vary, and the file carries the encoder") {
    const motion_database db = learned_database();
    REQUIRE(db.layout.groups.size() == 4);
    CHECK(db.layout.groups[3].name == "learned");
    CHECK(db.layout.groups[3].weight == 0.5f);
    CHECK(db.layout.learned_code_size() == 3);
    CHECK(db.feature_dimension() == 45 + 3);
    // The codes follow the motion: not one value for every frame.
    const std::size_t at = db.layout.offset(3);
    float lo = 1e9f, hi = -1e9f;
    for (std::size_t f = 0; f < db.frame_count(); ++f) lo = std::min(lo, db.normalized_row(f)[at]), hi = std::max(hi, db.normalized_row(f)[at]);
    CHECK(hi - lo > 0.5f);

    const motion_database back = load_database(serialize_database(db), "learned.s2mdb");
    REQUIRE(back.learned_encoder);
    CHECK(back.layout == db.layout);
    REQUIRE(back.normalized.size() == db.normalized.size());
    double worst = 0;
    for (std::size_t i = 0; i < db.normalized.size(); ++i) worst = std::max(worst, double(std::abs(back.normalized[i] - db.normalized[i])));
    CHECK(worst < 0.02);  // the file's rotation quantisation only

    // raw_features on motion from outside the database gives what the database stores for it.
    clip_kinematics k;
    const auto take = synthetic_take(0, 30);
    k.compute(take.skel, take.motion, db.root);
    std::vector<float> raw(k.frame_count * db.feature_dimension());
    db.raw_features(k, raw);
    const std::size_t d = db.feature_dimension();
    for (std::size_t f : {0u, 7u, 29u}) {
        std::vector<float> row(raw.begin() + std::ptrdiff_t(f * d), raw.begin() + std::ptrdiff_t((f + 1) * d));
        db.normalizer.apply_in_place(row);
        for (std::size_t v = 0; v < d; ++v) CHECK(row[v] == doctest::Approx(db.normalized_row(f)[v]).epsilon(1e-4));
    }
}

TEST_CASE("a database whose layout has a learned group needs its encoder, of the same code size") {
    motion_database db = learned_database();
    db.learned_encoder.reset();  // the layout keeps the group: the file has no LENC section
    try {
        (void)load_database(serialize_database(db), "db.s2mdb");
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(std::string(e.what()) == "db.s2mdb@32: the layout has a learned group but there is no LENC section (its encoder)");
    }
    CHECK_THROWS_WITH_AS(db.compute_derived(), "database: the feature layout has a learned group (3 values) but no learned encoder",
                         s2m::error);
    db = learned_database();
    db.layout.groups[3].terms[0].index = 4;
    try {
        (void)load_database(serialize_database(db), "db.s2mdb");
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(std::string(e.what()).find("the LENC encoder's code has 3 values, the layout's learned group 4") != std::string::npos);
    }
    db = learned_database();
    db.layout.groups[0].terms.push_back({feature_term_kind::learned_code, 3});
    try {
        (void)load_database(serialize_database(db), "db.s2mdb");
        FAIL("no error");
    } catch (const s2m::error& e) {
        CHECK(std::string(e.what()).find("a layout has at most one learned_code term") != std::string::npos);
    }
}

TEST_CASE("a broken encoder inside a database file is an error naming the LENC section") {
    std::string bytes = serialize_database(learned_database());
    const auto at = bytes.find("s2m-pose-window-encoder-1");
    REQUIRE(at != std::string::npos);
    bytes[at] = 'x';  // the encoder's format, with the checksum made valid again
    const std::uint64_t sum = XXH3_64bits(bytes.data() + db_format::header_size, bytes.size() - db_format::header_size);
    std::memcpy(bytes.data() + 24, &sum, 8);
    try {
        (void)load_database(bytes, "db.s2mdb");
        FAIL("no error");
    } catch (const s2m::error& e) {
        const std::string what = e.what();
        CHECK(what.rfind("db.s2mdb@", 0) == 0);
        CHECK(what.find(" (LENC): /__metadata__/format: 'x2m-pose-window-encoder-1' is not") != std::string::npos);
    }
}

TEST_CASE("the committed database fixture with a learned group loads, its encoder from the file") {
    const motion_database db = load_database(io::read_file(test::fixture("db/tiny_learned.s2mdb")), "tiny_learned.s2mdb");
    REQUIRE(db.learned_encoder);
    CHECK(db.layout.learned_code_size() == 3);
    CHECK(db.learned_encoder->joint_names().size() == 2);
    CHECK(db.frame_count() == 8);
    // Written again, the file is the same bytes: the encoder travels unchanged.
    CHECK(serialize_database(db) == io::read_file(test::fixture("db/tiny_learned.s2mdb")));
}
