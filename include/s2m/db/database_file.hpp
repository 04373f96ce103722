// The motion database file (.s2mdb), version 1. Little-endian throughout.
//
//   offset 0   magic      8 bytes  "S2MDB\r\n\x1a"  (the CR LF and ^Z catch text-mode mangling)
//          8   version    u32      1
//         12   reserved   u32      0
//         16   size       u64      payload bytes that follow the header
//         24   checksum   u64      XXH3-64 of the payload
//         32   payload    sections: tag (4 ASCII) | reserved u32 | size u64 | data | zero padding to 8
//
//   META  JSON: skeleton, character root, contact rule, animated joints, clips, feature layout,
//         scaling, frame count, provenance (how the file was made, under which license)
//   ROTQ  local rotations, frame-major, 6 bytes each: "smallest three" quantised to 15 bits per
//         component (index of the dropped largest component in bits 45-46 of a 48-bit word);
//         worst angle error about 1.2e-4 rad (tested), so FK moves joints by about 0.1 mm
//   TRNS  local translations of the animated joints, frame-major, 3 x float32 meters each
//   LENC  (only with a learned feature group) the learned encoder, its safetensors file as it was
//         read (features/pose_window_encoder.hpp), so that codes are recomputed from the motion too
//
// Contacts and features are recomputed on load (compute_derived), so they always match the code.
// Errors name the byte offset: `db.s2mdb@24: checksum mismatch (the file is corrupt)`.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/io/file.hpp>

#include <nlohmann/json.hpp>

#define XXH_INLINE_ALL
#include <xxhash.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace s2m {

static_assert(std::endian::native == std::endian::little, "the database format is little-endian");

namespace db_format {

inline constexpr char magic[8] = {'S', '2', 'M', 'D', 'B', '\r', '\n', '\x1a'};
inline constexpr std::uint32_t version = 1;
inline constexpr std::size_t header_size = 32;

/// Smallest-three quaternion encoding in 48 bits.
inline std::uint64_t encode_rotation(quatf q) noexcept {
    float c[4] = {q.x(), q.y(), q.z(), q.w()};
    const float norm = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2] + c[3] * c[3]);
    int big = 0;
    for (int i = 0; i < 4; ++i) {
        c[i] = norm > 0 ? c[i] / norm : (i == 3 ? 1.0f : 0.0f);
        if (std::abs(c[i]) > std::abs(c[big])) big = i;
    }
    const float sign = c[big] < 0 ? -1.0f : 1.0f;  // q and -q are one rotation: keep the largest positive
    constexpr float range = 0.70710678f;            // the others are within +-1/sqrt(2)
    std::uint64_t word = std::uint64_t(big) << 45;
    int shift = 30;
    for (int i = 0; i < 4; ++i) {
        if (i == big) continue;
        const float v = std::clamp(sign * c[i] / range, -1.0f, 1.0f);
        word |= std::uint64_t(std::lround((v + 1.0f) * 0.5f * 32767.0f)) << shift;
        shift -= 15;
    }
    return word;
}

inline quatf decode_rotation(std::uint64_t word) noexcept {
    const int big = int((word >> 45) & 3);
    constexpr float range = 0.70710678f;
    float c[4];
    int shift = 30;
    float sum = 0;
    for (int i = 0; i < 4; ++i) {
        if (i == big) continue;
        const float v = (float((word >> shift) & 0x7FFF) / 32767.0f * 2.0f - 1.0f) * range;
        c[i] = v;
        sum += v * v;
        shift -= 15;
    }
    c[big] = std::sqrt(std::max(0.0f, 1.0f - sum));  // unit by construction
    return quatf(c[3], c[0], c[1], c[2]);
}

inline void put_u32(std::string& out, std::uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); }
inline void put_u64(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); }

inline void put_section(std::string& out, const char (&tag)[5], std::string_view data) {
    out.append(tag, 4);
    put_u32(out, 0);
    put_u64(out, data.size());
    out.append(data);
    out.append((8 - data.size() % 8) % 8, '\0');
}

}  // namespace db_format

/// The file's bytes.
inline std::string serialize_database(const motion_database& db) {
    using nlohmann::json;
    json meta;
    json& sk = meta["skeleton"];
    sk["names"] = db.skel.names;
    sk["parents"] = db.skel.parents;
    for (const auto& o : db.skel.offsets) sk["offsets"].push_back({o.x(), o.y(), o.z()});
    for (const auto& e : db.skel.end_sites)
        sk["end_sites"].push_back(e ? json::array({e->x(), e->y(), e->z()}) : json(nullptr));
    meta["root"] = {{"joint", db.root.joint},
                    {"forward_axis", {db.root.forward_axis.x(), db.root.forward_axis.y(), db.root.forward_axis.z()}}};
    meta["contacts"] = {{"joints", db.contacts_rule.joints},
                        {"max_height", db.contacts_rule.max_height},
                        {"max_speed", db.contacts_rule.max_speed}};
    meta["translated_joints"] = db.translated_joints;
    for (const auto& c : db.clips)
        meta["clips"].push_back({{"name", c.name},
                                 {"content", c.labels.content},
                                 {"style", c.labels.style},
                                 {"text", c.labels.text},
                                 {"first_frame", c.first_frame},
                                 {"frame_count", c.frame_count},
                                 {"frame_time", c.frame_time}});
    for (const auto& g : db.layout.groups) {
        json terms = json::array();
        for (const auto& t : g.terms) terms.push_back({int(t.kind), t.index});
        meta["layout"].push_back({{"name", g.name}, {"weight", g.weight}, {"terms", terms}});
    }
    meta["scaling"] = db.scaling == feature_normalizer::scaling::per_group ? "per_group" : "per_dimension";
    meta["frame_count"] = db.frame_count();
    meta["rotation_encoding"] = "smallest-three-15";
    meta["provenance"] = db.provenance;
    meta["file_meters_per_unit"] = db.file_meters_per_unit;

    std::string rot;
    rot.reserve(db.rotations.size() * 6);
    for (const auto& q : db.rotations) {
        const std::uint64_t w = db_format::encode_rotation(q);
        rot.append(reinterpret_cast<const char*>(&w), 6);
    }
    const std::string_view trn(reinterpret_cast<const char*>(db.translations.data()),
                               db.translations.size() * sizeof(vec3f));
    static_assert(sizeof(vec3f) == 12);

    std::string payload;
    db_format::put_section(payload, "META", meta.dump());
    db_format::put_section(payload, "ROTQ", rot);
    db_format::put_section(payload, "TRNS", trn);
    if (db.learned_encoder) db_format::put_section(payload, "LENC", db.learned_encoder->bytes());

    std::string out(db_format::magic, 8);
    db_format::put_u32(out, db_format::version);
    db_format::put_u32(out, 0);
    db_format::put_u64(out, payload.size());
    db_format::put_u64(out, XXH3_64bits(payload.data(), payload.size()));
    out += payload;
    return out;
}

inline void save_database(const std::filesystem::path& path, const motion_database& db) {
    io::write_file_atomic(path, serialize_database(db));
}

namespace detail {

class database_reader {
public:
    database_reader(std::string_view bytes, std::string_view source) : b_(bytes), src_(source) {}

    motion_database run() {
        if (b_.size() < db_format::header_size) {
            if (b_.size() < 8 || std::memcmp(b_.data(), db_format::magic, 8) != 0) fail(0, "not a story2motion database (no S2MDB header)");
            fail(b_.size(), "truncated header (" + std::to_string(b_.size()) + " of 32 bytes)");
        }
        if (std::memcmp(b_.data(), db_format::magic, 8) != 0) fail(0, "not a story2motion database (bad magic)");
        const std::uint32_t ver = u32(8);
        if (ver != db_format::version)
            fail(8, "unsupported database version " + std::to_string(ver) + " (this build reads version " +
                        std::to_string(db_format::version) + ")");
        const std::uint64_t size = u64(16);
        const std::size_t have = b_.size() - db_format::header_size;
        if (size > have) fail(b_.size(), "truncated: the header promises " + std::to_string(size) + " payload bytes, the file has " + std::to_string(have));
        if (size < have) fail(db_format::header_size + size, "trailing data after the payload");
        const std::string_view payload = b_.substr(db_format::header_size);
        if (XXH3_64bits(payload.data(), payload.size()) != u64(24)) fail(24, "checksum mismatch (the file is corrupt)");

        std::string_view meta, rot, trn, lenc;
        std::size_t meta_at = 0, rot_at = 0, trn_at = 0, lenc_at = 0;
        for (std::size_t at = db_format::header_size; at < b_.size();) {
            if (b_.size() - at < 16) fail(at, "truncated section header");
            const std::string_view tag = b_.substr(at, 4);
            const std::uint64_t n = u64(at + 8);
            const std::size_t data_at = at + 16;
            if (n > b_.size() - data_at) fail(at + 8, "section '" + printable(tag) + "' runs past the end of the file");
            const std::string_view data = b_.substr(data_at, std::size_t(n));
            if (tag == "META") meta = data, meta_at = data_at;
            else if (tag == "ROTQ") rot = data, rot_at = data_at;
            else if (tag == "TRNS") trn = data, trn_at = data_at;
            else if (tag == "LENC") lenc = data, lenc_at = data_at;
            // Unknown sections are skipped: later versions may add some.
            at = data_at + std::size_t(n) + std::size_t((8 - n % 8) % 8);
        }
        if (!meta_at) fail(db_format::header_size, "no META section");
        if (!rot_at) fail(db_format::header_size, "no ROTQ section");
        if (!trn_at) fail(db_format::header_size, "no TRNS section");

        motion_database db;
        read_meta(meta, meta_at, db);
        const std::size_t frames = frame_count_;
        const std::size_t nj = db.skel.size(), nt = db.translated_joints.size();
        if (rot.size() != frames * nj * 6)
            fail(rot_at, "ROTQ has " + std::to_string(rot.size()) + " bytes, expected " + std::to_string(frames * nj * 6));
        if (trn.size() != frames * nt * 12)
            fail(trn_at, "TRNS has " + std::to_string(trn.size()) + " bytes, expected " + std::to_string(frames * nt * 12));
        db.rotations.resize(frames * nj);
        for (std::size_t i = 0; i < db.rotations.size(); ++i) {
            std::uint64_t w = 0;
            std::memcpy(&w, rot.data() + i * 6, 6);
            db.rotations[i] = db_format::decode_rotation(w);
        }
        db.translations.resize(frames * nt);
        for (std::size_t i = 0; i < db.translations.size(); ++i) {
            float v[3];
            std::memcpy(v, trn.data() + i * 12, 12);
            db.translations[i] = vec3f(v[0], v[1], v[2]);
            if (!db.translations[i].allFinite()) fail(trn_at + i * 12, "translation is not a finite number");
        }
        if (const std::size_t code = db.layout.learned_code_size()) {
            if (!lenc_at) fail(db_format::header_size, "the layout has a learned group but there is no LENC section (its encoder)");
            const std::string where = std::string(src_) + "@" + std::to_string(lenc_at) + " (LENC)";
            auto enc = std::make_shared<pose_window_encoder>(pose_window_encoder::parse(std::string(lenc), where));
            if (enc->code_size() != code)
                fail(lenc_at, "the LENC encoder's code has " + std::to_string(enc->code_size()) + " values, the layout's learned group " +
                                  std::to_string(code));
            db.learned_encoder = std::move(enc);
        }
        db.compute_derived();
        return db;
    }

private:
    std::string_view b_;
    std::string_view src_;
    std::size_t frame_count_ = 0;

    [[noreturn]] void fail(std::size_t offset, std::string what) const { throw error::at_offset(src_, offset, std::move(what)); }

    static std::string printable(std::string_view s) {
        std::string o;
        for (char c : s) o += (c >= 0x20 && c < 0x7f) ? c : '?';
        return o;
    }
    std::uint32_t u32(std::size_t at) const {
        std::uint32_t v;
        std::memcpy(&v, b_.data() + at, 4);
        return v;
    }
    std::uint64_t u64(std::size_t at) const {
        std::uint64_t v;
        std::memcpy(&v, b_.data() + at, 8);
        return v;
    }

    void read_meta(std::string_view text, std::size_t at, motion_database& db) {
        using nlohmann::json;
        const json m = json::parse(text.begin(), text.end(), nullptr, false);
        if (m.is_discarded() || !m.is_object()) fail(at, "META is not a JSON object");
        auto bad = [&](const std::string& pointer, const std::string& what) -> void {
            fail(at, "META " + pointer + ": " + what);
        };
        auto get = [&](const json& j, const char* key, const std::string& pointer) -> const json& {
            if (!j.is_object() || !j.contains(key)) bad(pointer + "/" + key, "missing");
            return j.at(key);
        };
        auto number = [&](const json& j, const std::string& pointer) -> double {
            if (!j.is_number()) bad(pointer, "must be a number");
            const double v = j.get<double>();
            if (!std::isfinite(v)) bad(pointer, "must be finite");
            return v;
        };
        auto index = [&](const json& j, const std::string& pointer, std::size_t limit) -> std::size_t {
            if (!j.is_number_unsigned() || j.get<std::uint64_t>() >= limit)
                bad(pointer, "must be an integer below " + std::to_string(limit));
            return std::size_t(j.get<std::uint64_t>());
        };
        auto string = [&](const json& j, const std::string& pointer) -> std::string {
            if (!j.is_string()) bad(pointer, "must be a string");
            return j.get<std::string>();
        };
        auto vec = [&](const json& j, const std::string& pointer) -> vec3d {
            if (!j.is_array() || j.size() != 3) bad(pointer, "must be [x, y, z]");
            return {number(j[0], pointer + "/0"), number(j[1], pointer + "/1"), number(j[2], pointer + "/2")};
        };
        auto array = [&](const json& j, const std::string& pointer) -> const json& {
            if (!j.is_array()) bad(pointer, "must be an array");
            return j;
        };

        const json& sk = get(m, "skeleton", "");
        const json& names = array(get(sk, "names", "/skeleton"), "/skeleton/names");
        const std::size_t n = names.size();
        if (n == 0 || n > 4096) bad("/skeleton/names", "must have 1 to 4096 joints");
        const json& parents = array(get(sk, "parents", "/skeleton"), "/skeleton/parents");
        const json& offsets = array(get(sk, "offsets", "/skeleton"), "/skeleton/offsets");
        const json& sites = array(get(sk, "end_sites", "/skeleton"), "/skeleton/end_sites");
        if (parents.size() != n || offsets.size() != n || sites.size() != n)
            bad("/skeleton", "names, parents, offsets and end_sites must have the same length");
        for (std::size_t j = 0; j < n; ++j) {
            const std::string p = std::to_string(j);
            const json& par = parents[j];
            if (!par.is_number_integer() || par.get<long long>() < -1 || par.get<long long>() >= (long long)j)
                bad("/skeleton/parents/" + p, "must be -1 or an earlier joint");
            std::optional<vec3d> site;
            if (!sites[j].is_null()) site = vec(sites[j], "/skeleton/end_sites/" + p);
            db.skel.add_joint(string(names[j], "/skeleton/names/" + p), int(par.get<long long>()),
                              vec(offsets[j], "/skeleton/offsets/" + p));
            db.skel.end_sites[j] = site;
        }

        const json& root = get(m, "root", "");
        db.root.joint = index(get(root, "joint", "/root"), "/root/joint", n);
        db.root.forward_axis = vec(get(root, "forward_axis", "/root"), "/root/forward_axis");

        const json& ct = get(m, "contacts", "");
        const json& cj = array(get(ct, "joints", "/contacts"), "/contacts/joints");
        const json& ch = array(get(ct, "max_height", "/contacts"), "/contacts/max_height");
        if (cj.size() != 4 || ch.size() != 4) bad("/contacts", "needs 4 joints and 4 heights");
        for (std::size_t i = 0; i < 4; ++i) {
            db.contacts_rule.joints[i] = index(cj[i], "/contacts/joints/" + std::to_string(i), n);
            db.contacts_rule.max_height[i] = number(ch[i], "/contacts/max_height/" + std::to_string(i));
        }
        db.contacts_rule.max_speed = number(get(ct, "max_speed", "/contacts"), "/contacts/max_speed");

        const json& tj = array(get(m, "translated_joints", ""), "/translated_joints");
        for (std::size_t i = 0; i < tj.size(); ++i)
            db.translated_joints.push_back(std::uint32_t(index(tj[i], "/translated_joints/" + std::to_string(i), n)));

        const json& fc = get(m, "frame_count", "");
        if (!fc.is_number_unsigned() || fc.get<std::uint64_t>() > 0xFFFFFFFFu) bad("/frame_count", "must be a frame count");
        frame_count_ = std::size_t(fc.get<std::uint64_t>());

        const json& clips = array(get(m, "clips", ""), "/clips");
        std::uint64_t next = 0;
        for (std::size_t i = 0; i < clips.size(); ++i) {
            const std::string p = "/clips/" + std::to_string(i);
            const json& c = clips[i];
            db_clip out;
            out.name = string(get(c, "name", p), p + "/name");
            out.labels.content = string(get(c, "content", p), p + "/content");
            out.labels.style = string(get(c, "style", p), p + "/style");
            out.labels.text = string(get(c, "text", p), p + "/text");
            const json& first = get(c, "first_frame", p);
            const json& count = get(c, "frame_count", p);
            if (!first.is_number_unsigned() || first.get<std::uint64_t>() != next)
                bad(p + "/first_frame", "must be " + std::to_string(next) + " (clips are contiguous)");
            if (!count.is_number_unsigned() || count.get<std::uint64_t>() == 0 ||
                count.get<std::uint64_t>() > frame_count_ - next)
                bad(p + "/frame_count", "must be 1 to " + std::to_string(frame_count_ - next));
            out.first_frame = std::uint32_t(next);
            out.frame_count = std::uint32_t(count.get<std::uint64_t>());
            next += out.frame_count;
            out.frame_time = number(get(c, "frame_time", p), p + "/frame_time");
            if (!(out.frame_time > 0)) bad(p + "/frame_time", "must be positive");
            db.clips.push_back(std::move(out));
        }
        if (next != frame_count_) bad("/clips", "cover " + std::to_string(next) + " frames, not frame_count " + std::to_string(frame_count_));

        const json& layout = array(get(m, "layout", ""), "/layout");
        std::size_t learned_terms = 0;
        for (std::size_t g = 0; g < layout.size(); ++g) {
            const std::string p = "/layout/" + std::to_string(g);
            feature_group group;
            group.name = string(get(layout[g], "name", p), p + "/name");
            group.weight = float(number(get(layout[g], "weight", p), p + "/weight"));
            const json& terms = array(get(layout[g], "terms", p), p + "/terms");
            for (std::size_t t = 0; t < terms.size(); ++t) {
                const std::string tp = p + "/terms/" + std::to_string(t);
                if (!terms[t].is_array() || terms[t].size() != 2) bad(tp, "must be [kind, index]");
                const auto kind = feature_term_kind(index(terms[t][0], tp + "/0", 5));
                const bool joint_term = kind == feature_term_kind::joint_position || kind == feature_term_kind::joint_velocity;
                const bool learned = kind == feature_term_kind::learned_code;
                const auto idx = std::uint32_t(index(terms[t][1], tp + "/1", joint_term ? n : learned ? 1025 : 100000));
                if (learned && idx == 0) bad(tp + "/1", "a learned code has at least one value");
                if (learned && learned_terms++ > 0) bad(tp, "a layout has at most one learned_code term");
                group.terms.push_back({kind, idx});
            }
            db.layout.groups.push_back(std::move(group));
        }
        const std::string scaling = string(get(m, "scaling", ""), "/scaling");
        if (scaling == "per_group") db.scaling = feature_normalizer::scaling::per_group;
        else if (scaling == "per_dimension") db.scaling = feature_normalizer::scaling::per_dimension;
        else bad("/scaling", "must be per_dimension or per_group");
        if (m.contains("rotation_encoding") && m["rotation_encoding"] != "smallest-three-15")
            bad("/rotation_encoding", "unknown encoding");
        if (m.contains("provenance")) db.provenance = string(m["provenance"], "/provenance");
        if (m.contains("file_meters_per_unit")) {
            const double u = number(m["file_meters_per_unit"], "/file_meters_per_unit");
            if (!(u > 0 && u < 1e3)) bad("/file_meters_per_unit", "must be a positive number of meters per unit");
            db.file_meters_per_unit = u;
        }
    }
};

}  // namespace detail

/// Loads a database from its bytes (a file read or mapped, or an embedded array).
inline motion_database load_database(std::string_view bytes, std::string_view source = "<memory>") {
    return detail::database_reader(bytes, source).run();
}

inline motion_database load_database_file(const std::filesystem::path& path) {
    const io::mapped_file f(path);
    return load_database(f.text(), path.string());
}

}  // namespace s2m
