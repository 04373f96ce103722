// The GLB writer, read back by a small GLB parser of the test's own: container layout, nodes and
// hierarchy, skins, sampler accessors, and forward kinematics of the decoded animation against the
// clip's at every frame; the streamed writer against the whole-clip one; edge cases and errors.
#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 misreports -Wrestrict on bvh_reader.hpp's `"'" + printable(tok) + "'"` once inlined here.
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "../test_util.hpp"

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/io/bvh.hpp>
#include <s2m/io/gltf_writer.hpp>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

using namespace s2m;
namespace fs = std::filesystem;

namespace {

std::uint32_t u32_at(std::span<const std::byte> b, std::size_t at) {
    std::uint32_t v = 0;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

struct glb {
    nlohmann::json doc;
    std::vector<std::byte> bin;

    /// An accessor's floats, checking that it is tightly packed floats inside its view.
    std::vector<float> floats(std::size_t index, std::size_t components) const {
        const auto& a = doc["accessors"][index];
        REQUIRE(a["componentType"] == 5126);
        const auto& v = doc["bufferViews"][a["bufferView"].get<std::size_t>()];
        REQUIRE_FALSE(v.contains("byteStride"));
        const std::size_t offset = v.value("byteOffset", std::size_t(0)) + a.value("byteOffset", std::size_t(0));
        const std::size_t n = a["count"].get<std::size_t>() * components;
        REQUIRE(a.value("byteOffset", std::size_t(0)) + n * 4 <= v["byteLength"].get<std::size_t>());
        REQUIRE(offset % 4 == 0);
        REQUIRE(offset + n * 4 <= bin.size());
        std::vector<float> out(n);
        std::memcpy(out.data(), bin.data() + offset, n * 4);
        return out;
    }
};

/// Parses a GLB, checking the container: header, 4-byte aligned chunks, JSON padded with spaces,
/// BIN padded with zeros, the length in the header.
glb parse_glb(std::span<const std::byte> b) {
    REQUIRE(b.size() >= 20);
    CHECK(u32_at(b, 0) == 0x46546C67);  // "glTF"
    CHECK(u32_at(b, 4) == 2);
    CHECK(u32_at(b, 8) == b.size());
    const std::uint32_t json_length = u32_at(b, 12);
    CHECK(u32_at(b, 16) == 0x4E4F534A);  // "JSON"
    CHECK(json_length % 4 == 0);
    REQUIRE(20 + std::size_t(json_length) <= b.size());
    const std::string text(reinterpret_cast<const char*>(b.data() + 20), json_length);
    glb g;
    g.doc = nlohmann::json::parse(text);
    const std::size_t end_of_json = text.find_last_of('}') + 1;
    CHECK(text.find_first_not_of(' ', end_of_json) == std::string::npos);  // padding: spaces only
    const std::size_t bin_at = 20 + json_length;
    if (bin_at == b.size()) {
        CHECK_FALSE(g.doc.contains("buffers"));
        return g;
    }
    REQUIRE(bin_at + 8 <= b.size());
    const std::uint32_t bin_length = u32_at(b, bin_at);
    CHECK(u32_at(b, bin_at + 4) == 0x004E4942);  // "BIN\0"
    CHECK(bin_length % 4 == 0);
    REQUIRE(bin_at + 8 + bin_length == b.size());
    g.bin.assign(b.begin() + std::ptrdiff_t(bin_at + 8), b.end());
    const std::size_t used = g.doc["buffers"][0]["byteLength"].get<std::size_t>();
    REQUIRE(used <= bin_length);
    CHECK(bin_length - used < 4);
    for (std::size_t i = used; i < bin_length; ++i) CHECK(g.bin[i] == std::byte{0});
    return g;
}

/// What a reader of the file would get: the skeleton of the nodes and the decoded animation as a clip.
struct decoded {
    skeleton skel;
    clip motion;
    std::vector<float> times;
};

decoded decode(const glb& g) {
    decoded d;
    const auto& nodes = g.doc["nodes"];
    const std::size_t n = nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i)
        for (const auto& c : nodes[i].value("children", nlohmann::json::array())) {
            const auto k = c.get<std::size_t>();
            REQUIRE(k > i);  // joint order: parents first
            REQUIRE(parent[k] == -1);
            parent[k] = int(i);
        }
    for (std::size_t i = 0; i < n; ++i) {
        const auto t = nodes[i].value("translation", std::vector<double>{0, 0, 0});
        d.skel.add_joint(nodes[i]["name"].get<std::string>(), parent[i], vec3d(t[0], t[1], t[2]));
        CHECK_FALSE(nodes[i].contains("rotation"));
        CHECK_FALSE(nodes[i].contains("matrix"));
    }
    if (!g.doc.contains("animations")) return d;
    REQUIRE(g.doc["animations"].size() == 1);
    const auto& anim = g.doc["animations"][0];
    std::map<std::pair<std::size_t, std::string>, std::size_t> output;  // (node, path) -> accessor
    std::optional<std::size_t> input;
    for (const auto& ch : anim["channels"]) {
        const auto& sampler = anim["samplers"][ch["sampler"].get<std::size_t>()];
        CHECK(sampler["interpolation"] == "LINEAR");
        if (!input) input = sampler["input"].get<std::size_t>();
        CHECK(sampler["input"] == *input);  // one time line for every channel
        const auto key = std::pair(ch["target"]["node"].get<std::size_t>(), ch["target"]["path"].get<std::string>());
        CHECK(output.count(key) == 0);
        output[key] = sampler["output"].get<std::size_t>();
    }
    REQUIRE(input);
    d.times = g.floats(*input, 1);
    const auto& in = g.doc["accessors"][*input];
    REQUIRE(in.contains("min"));
    REQUIRE(in.contains("max"));
    CHECK(in["min"][0].get<double>() == double(*std::min_element(d.times.begin(), d.times.end())));
    CHECK(in["max"][0].get<double>() == double(*std::max_element(d.times.begin(), d.times.end())));
    const std::size_t frames = d.times.size();
    d.motion.resize(frames, n);
    d.motion.frame_time = frames > 1 ? double(d.times[1]) : 1.0 / 30;
    for (std::size_t j = 0; j < n; ++j) {
        REQUIRE(output.count({j, "rotation"}));
        const auto q = g.floats(output[{j, "rotation"}], 4);
        REQUIRE(q.size() == frames * 4);
        const bool moves = output.count({j, "translation"}) > 0;
        const auto t = moves ? g.floats(output[{j, "translation"}], 3) : std::vector<float>();
        for (std::size_t f = 0; f < frames; ++f) {
            d.motion.rotations_at(f)[j] = quatd(q[4 * f + 3], q[4 * f], q[4 * f + 1], q[4 * f + 2]);
            d.motion.translations_at(f)[j] =
                moves ? vec3d(t[3 * f], t[3 * f + 1], t[3 * f + 2]) : d.skel.offsets[j];
        }
    }
    for (const auto& [key, accessor] : output) CHECK(key.first < n);
    return d;
}

/// The largest distance between the joints' FK positions of two clips on two skeletons, over frames.
double max_fk_difference(const skeleton& a, const clip& ca, const skeleton& b, const clip& cb) {
    REQUIRE(ca.frame_count() == cb.frame_count());
    const auto pa = global_positions(a, ca), pb = global_positions(b, cb);
    double worst = 0;
    for (std::size_t i = 0; i < pa.size(); ++i) worst = std::max(worst, (pa[i] - pb[i]).norm());
    return worst;
}

std::vector<std::byte> read_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::byte> out(c.size());
    std::memcpy(out.data(), c.data(), c.size());
    return out;
}

fs::path scratch_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("s2m_test_gltf_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// Everything a GLB of `d` must satisfy.
void check_take(const bvh::document& d) {
    gltf::write_options o;
    o.copyright = "CC BY-NC 4.0, Bandai Namco Research Motion Dataset";
    o.extras = {{"source", "test"}};
    const auto bytes = gltf::write_glb(d.skel, d.motion, o);
    const glb g = parse_glb(bytes);
    CHECK(g.doc["asset"]["version"] == "2.0");
    CHECK(g.doc["asset"]["generator"] == "story2motion");
    CHECK(g.doc["asset"]["copyright"] == o.copyright);
    CHECK(g.doc["extras"]["source"] == "test");

    const decoded r = decode(g);
    const std::size_t n = d.skel.size(), frames = d.motion.frame_count();
    REQUIRE(r.skel.size() == n);
    CHECK(r.skel.names == d.skel.names);
    CHECK(r.skel.parents == d.skel.parents);
    for (std::size_t j = 0; j < n; ++j) CHECK((r.skel.offsets[j] - d.skel.offsets[j]).norm() < 1e-12);

    // The scene's roots are the skeleton's roots.
    std::vector<std::size_t> roots;
    for (std::size_t j = 0; j < n; ++j)
        if (d.skel.parents[j] < 0) roots.push_back(j);
    CHECK(g.doc["scenes"][g.doc["scene"].get<std::size_t>()]["nodes"].get<std::vector<std::size_t>>() == roots);

    // One skin per root tree, covering every node once; inverse bind matrices undo the rest pose.
    std::vector<int> covered(n, 0);
    const auto rest = global_positions(d.skel, [&] {
        clip c;
        c.append(pose<double>::rest(d.skel));
        c.joint_count = n;
        return c;
    }());
    REQUIRE(g.doc["skins"].size() == roots.size());
    for (std::size_t s = 0; s < roots.size(); ++s) {
        const auto& skin = g.doc["skins"][s];
        const auto joints = skin["joints"].get<std::vector<std::size_t>>();
        CHECK(skin["skeleton"] == roots[s]);
        const auto ibm = g.floats(skin["inverseBindMatrices"].get<std::size_t>(), 16);
        REQUIRE(ibm.size() == joints.size() * 16);
        for (std::size_t k = 0; k < joints.size(); ++k) {
            ++covered[joints[k]];
            const Eigen::Map<const Eigen::Matrix4f> m(&ibm[16 * k]);
            Eigen::Vector4d p(0, 0, 0, 1);
            p.head<3>() = rest[joints[k]];
            CHECK((m.cast<double>() * p - Eigen::Vector4d(0, 0, 0, 1)).norm() < 1e-5);
            CHECK((m.topLeftCorner<3, 3>() - Eigen::Matrix3f::Identity()).norm() == 0.0f);
        }
    }
    for (std::size_t j = 0; j < n; ++j) CHECK(covered[j] == 1);

    if (frames == 0) {
        CHECK_FALSE(g.doc.contains("animations"));
        return;
    }
    CHECK(g.doc["animations"][0]["name"] == "motion");
    REQUIRE(r.times.size() == frames);
    for (std::size_t f = 0; f < frames; ++f) {
        CHECK(r.times[f] == float(double(f) * d.motion.frame_time));
        if (f > 0) CHECK(r.times[f] > r.times[f - 1]);
    }
    // Unit quaternions, and each the sign nearest the previous frame's.
    for (std::size_t f = 0; f < frames; ++f)
        for (std::size_t j = 0; j < n; ++j) {
            const quatd q = r.motion.frame(f).rotations[j];
            CHECK(std::abs(q.norm() - 1) < 1e-6);
            if (f > 0) CHECK(q.coeffs().dot(r.motion.frame(f - 1).rotations[j].coeffs()) >= 0);
        }
    CHECK(max_fk_difference(d.skel, d.motion, r.skel, r.motion) <= 1e-4);

    // Streamed, in blocks of a few frames (the transposition across blocks), to memory and to a file:
    // the same bytes.
    gltf::write_options so = o;
    so.translated_joints = gltf::moving_translations(d.skel, d.motion);
    so.block_bytes = 3 * (n * 16 + 64);
    gltf::glb_stream_writer w(d.skel, d.motion.frame_time, so);
    for (std::size_t f = 0; f < frames; ++f) w.add_frame(d.motion.frame(f));
    CHECK(w.frame_count() == frames);
    CHECK(w.finish() == bytes);

    const fs::path dir = scratch_dir("stream");
    const fs::path spool = dir / "frames.spool";
    gltf::glb_stream_writer w2(d.skel, d.motion.frame_time, so, spool);
    for (std::size_t f = 0; f < frames; ++f) w2.add_frame(d.motion.frame(f));
    CHECK(fs::exists(spool));
    w2.finish(dir / "out.glb");
    CHECK_FALSE(fs::exists(spool));  // the caller's spool is removed once the file is written
    CHECK(read_bytes(dir / "out.glb") == bytes);
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);  // no partial file left
    gltf::write_glb_file(dir / "whole.glb", d.skel, d.motion, o);
    CHECK(read_bytes(dir / "whole.glb") == bytes);
    fs::remove_all(dir);
}

}  // namespace

TEST_CASE("GLB of every good BVH fixture: container, nodes, skins, times, signs, forward kinematics, streaming") {
    const auto takes = test::files_with_extension(test::fixture("bvh/good"), ".bvh");
    REQUIRE(takes.size() >= 5);
    bool saw_empty = false, saw_one = false, saw_two_roots = false;
    for (const auto& path : takes) {
        CAPTURE(path.filename().string());
        const auto d = bvh::read_file(path);
        saw_empty |= d.motion.frame_count() == 0;
        saw_one |= d.motion.frame_count() == 1;
        int roots = 0;
        for (int p : d.skel.parents) roots += p < 0;
        saw_two_roots |= roots > 1;
        check_take(d);
    }
    // The edge cases are among the fixtures: 0 frames (a file without animation), 1 frame, two roots.
    CHECK(saw_empty);
    CHECK(saw_one);
    CHECK(saw_two_roots);
}

TEST_CASE("GLB of the CMU takes: forward kinematics within 0.1 mm at every frame") {
    const auto takes = test::files_with_extension(test::shared_dir() / "data" / "cmu-sample", ".bvh");
    if (takes.empty()) {
        MESSAGE("../shared/data/cmu-sample not available; skipped");
        return;
    }
    for (const auto& path : takes) {
        CAPTURE(path.filename().string());
        const auto d = bvh::read_file(path);
        REQUIRE(d.motion.frame_count() > 100);
        check_take(d);
    }
}

TEST_CASE("sign continuity: a rotation that turns past 180 degrees keeps its quaternions on one side") {
    skeleton s;
    s.add_joint("root", -1, vec3d(0, 1, 0));
    s.add_joint("arm", 0, vec3d(0.5, 0, 0));
    clip c;
    c.joint_count = 2;
    for (int f = 0; f < 90; ++f) {
        // Alternating signs in the input, as a careless producer might give them.
        const quatd q(Eigen::AngleAxisd(0.1 * f, vec3d::UnitY()));
        const quatd p(f % 2 ? -q.coeffs() : q.coeffs());
        c.rotations.push_back(p);
        c.rotations.push_back(quatd(-p.coeffs() * 2.0));  // not normalised either
        c.translations.push_back(vec3d(0.01 * f, 1, 0));
        c.translations.push_back(s.offsets[1]);
    }
    const decoded r = decode(parse_glb(gltf::write_glb(s, c)));
    REQUIRE(r.motion.frame_count() == 90);
    CHECK(r.motion.frame(0).rotations[0].w() >= 0);
    for (std::size_t f = 1; f < 90; ++f)
        for (std::size_t j = 0; j < 2; ++j)
            CHECK(r.motion.frame(f).rotations[j].coeffs().dot(r.motion.frame(f - 1).rotations[j].coeffs()) > 0);
    CHECK(max_fk_difference(s, c, r.skel, r.motion) <= 1e-5);
}

TEST_CASE("translation channels: the roots and moving joints by default, or the caller's list") {
    const auto d = bvh::read_file(test::fixture("bvh/good/minimal.bvh"));
    auto m = d.motion;
    m.translations_at(2)[2] += vec3d(0, 0.1, 0);  // Leg moves in frame 2
    CHECK(gltf::moving_translations(d.skel, m) == std::vector<std::size_t>{0, 2});
    auto count_translations = [](const glb& g) {
        int k = 0;
        for (const auto& ch : g.doc["animations"][0]["channels"]) k += ch["target"]["path"] == "translation";
        return k;
    };
    const glb all = parse_glb(gltf::write_glb(d.skel, m));
    CHECK(count_translations(all) == 2);
    CHECK(max_fk_difference(d.skel, m, decode(all).skel, decode(all).motion) <= 1e-5);
    gltf::write_options o;
    o.translated_joints = std::vector<std::size_t>{0};
    CHECK(count_translations(parse_glb(gltf::write_glb(d.skel, m, o))) == 1);
    // The stream writer, which cannot look ahead, defaults to the roots.
    gltf::glb_stream_writer w(d.skel, m.frame_time);
    for (std::size_t f = 0; f < m.frame_count(); ++f) w.add_frame(m.frame(f));
    CHECK(w.finish() == gltf::write_glb(d.skel, m, o));

    o.translated_joints = std::vector<std::size_t>{0, 7};
    CHECK_THROWS_AS(gltf::write_glb(d.skel, m, o), s2m::error);
    o.translated_joints = std::vector<std::size_t>{1, 1};
    CHECK_THROWS_AS(gltf::write_glb(d.skel, m, o), s2m::error);
}

TEST_CASE("float poses stream too, and a skeleton without skin is just nodes") {
    const auto d = bvh::read_file(test::fixture("bvh/good/roles.bvh"));
    basic_clip<float> f32;
    f32.joint_count = d.motion.joint_count;
    f32.frame_time = d.motion.frame_time;
    for (const auto& q : d.motion.rotations) f32.rotations.push_back(q.cast<float>());
    for (const auto& t : d.motion.translations) f32.translations.push_back(t.cast<float>());
    gltf::write_options o;
    o.skin = false;
    gltf::glb_stream_writer w(d.skel, d.motion.frame_time, o);
    for (std::size_t f = 0; f < f32.frame_count(); ++f) w.add_frame(f32.frame(f));
    const auto bytes = w.finish();
    CHECK(bytes == gltf::write_glb(d.skel, f32, [&] {
              auto p = o;
              p.translated_joints = std::vector<std::size_t>{0};
              return p;
          }()));
    const glb g = parse_glb(bytes);
    CHECK_FALSE(g.doc.contains("skins"));
    const decoded r = decode(g);
    CHECK(max_fk_difference(d.skel, d.motion, r.skel, r.motion) <= 1e-4);
}

TEST_CASE("GLB errors: a bad pose, bad use, an unwritable path (named, and no file left)") {
    const auto d = bvh::read_file(test::fixture("bvh/good/minimal.bvh"));
    gltf::glb_stream_writer w(d.skel, d.motion.frame_time);
    const pose<double> short_pose(2);
    CHECK_THROWS_AS(w.add_frame(short_pose), s2m::error);
    pose<double> bad = pose<double>::rest(d.skel);
    bad.rotations[1] = quatd(0, 0, 0, 0);
    CHECK_THROWS_AS(w.add_frame(bad), s2m::error);
    bad = pose<double>::rest(d.skel);
    bad.translations[0].x() = std::nan("");
    CHECK_THROWS_AS(w.add_frame(bad), s2m::error);
    CHECK(w.frame_count() == 0);
    w.add_frame(d.motion.frame(0));
    CHECK(w.frame_count() == 1);
    CHECK_FALSE(w.finish().empty());
    CHECK_THROWS_AS(w.finish(), s2m::error);
    CHECK_THROWS_AS(w.add_frame(d.motion.frame(0)), s2m::error);
    CHECK_THROWS_AS(gltf::glb_stream_writer(d.skel, 0.0), s2m::error);
    CHECK_THROWS_AS(gltf::write_glb(skeleton{}, clip{}), s2m::error);

    const fs::path dir = scratch_dir("errors");
    auto expect_named = [&](const fs::path& target, auto&& write) {
        CAPTURE(target.string());
        bool threw = false;
        try {
            write(target);
        } catch (const s2m::error& e) {
            threw = true;
            CHECK(std::string(e.what()).find(target.string()) != std::string::npos);
        }
        CHECK(threw);
    };
    // A folder that does not exist, and a target that is a folder (the rename fails).
    fs::create_directory(dir / "taken.glb");
    for (const fs::path& target : {dir / "missing" / "x.glb", dir / "taken.glb"}) {
        expect_named(target, [&](const fs::path& p) { gltf::write_glb_file(p, d.skel, d.motion); });
        expect_named(target, [&](const fs::path& p) {
            gltf::glb_stream_writer s(d.skel, d.motion.frame_time);
            for (std::size_t f = 0; f < d.motion.frame_count(); ++f) s.add_frame(d.motion.frame(f));
            s.finish(p);
        });
    }
    CHECK(fs::is_directory(dir / "taken.glb"));
    CHECK(std::distance(fs::directory_iterator(dir), fs::directory_iterator()) == 1);  // nothing else
    fs::remove_all(dir);
}
