// Binary glTF 2.0 (GLB) writer: a skeleton as a node hierarchy and a motion as one animation.
//
// What is written (meters, seconds):
// - one node per joint, in joint order (node i is joint i), named after it, with the joint's rest
//   offset as translation; the scene's root nodes are the skeleton's roots;
// - by default one skin per root tree (joints = that tree's nodes, inverse bind matrices of the rest
//   pose), because importers such as Blender's build an armature only from a skin; no mesh;
// - one animation (when there are frames): per joint a rotation channel (x, y, z, w; normalised and
//   sign-continuous between frames), per translated joint a translation channel, keyframe i at
//   time i * frame_time, LINEAR. A motion of 0 frames gives a valid file without animation.
//
// Streaming: `glb_stream_writer` takes frames one at a time and spools them, frame-major, to a
// temporary file; finish() knows the frame count, so it writes every channel's contiguous block
// (sampler accessors cannot be strided) by reading the spool in blocks of a bounded size and writing
// each channel's slice at its place in the output. Memory stays O(block + joints), whatever the length.
// `write_glb` does the same from a clip in memory, through the same code: the bytes are identical.
//
// Errors are s2m::error naming the output file (or "glTF writer" for bad arguments). Files are
// written under a temporary name and renamed when complete (io/file.hpp).
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/io/file.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <system_error>
#include <vector>

namespace s2m::gltf {

static_assert(std::endian::native == std::endian::little, "GLB is little-endian; add byte swapping");

struct write_options {
    std::string animation_name = "motion";
    std::string copyright;  // asset.copyright when not empty, e.g. the license of the motion data
    nlohmann::json extras;  // the root object's "extras" when not null (provenance, ...)
    bool skin = true;       // one skin per root tree, so that importers make an armature
    /// Joints that get a translation channel (the others keep their offset). nullopt: the roots for
    /// glb_stream_writer; for write_glb, which sees the whole clip, the roots and every joint whose
    /// translation moves (moving_translations()).
    std::optional<std::vector<std::size_t>> translated_joints;
    /// Memory bound of the transposition in finish() (one block of spooled frames).
    std::size_t block_bytes = std::size_t(4) << 20;
};

/// The roots and every joint whose translation differs from its offset by more than `tolerance`
/// meters at some frame: the joints that need a translation channel.
template <class T>
std::vector<std::size_t> moving_translations(const skeleton& s, const basic_clip<T>& c, double tolerance = 1e-6) {
    std::vector<bool> moves(s.size(), false);
    for (std::size_t j = 0; j < s.size(); ++j) moves[j] = s.parents[j] < 0;
    for (std::size_t f = 0; f < c.frame_count(); ++f) {
        const auto p = c.frame(f);
        for (std::size_t j = 0; j < s.size(); ++j)
            if (!moves[j] && (p.translations[j].template cast<double>() - s.offsets[j]).norm() > tolerance)
                moves[j] = true;
    }
    std::vector<std::size_t> out;
    for (std::size_t j = 0; j < s.size(); ++j)
        if (moves[j]) out.push_back(j);
    return out;
}

namespace detail {

inline constexpr std::uint32_t glb_magic = 0x46546C67;  // "glTF"
inline constexpr std::uint32_t chunk_json = 0x4E4F534A;  // "JSON"
inline constexpr std::uint32_t chunk_bin = 0x004E4942;   // "BIN\0"

/// Checks the joint list and returns it sorted; throws for an index out of range or a duplicate.
inline std::vector<std::size_t> checked_translated(const skeleton& s, const write_options& o,
                                                   std::vector<std::size_t> fallback) {
    std::vector<std::size_t> t = o.translated_joints ? *o.translated_joints : std::move(fallback);
    std::sort(t.begin(), t.end());
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (t[k] >= s.size())
            throw error("glTF writer", "translated joint " + std::to_string(t[k]) + " is not a joint of the skeleton (" +
                                           std::to_string(s.size()) + " joints)");
        if (k > 0 && t[k] == t[k - 1])
            throw error("glTF writer", "translated joint " + std::to_string(t[k]) + " is listed twice");
    }
    return t;
}

inline std::vector<std::size_t> roots_of(const skeleton& s) {
    std::vector<std::size_t> r;
    for (std::size_t j = 0; j < s.size(); ++j)
        if (s.parents[j] < 0) r.push_back(j);
    return r;
}

/// Turns poses into the spooled record of one frame: 4 floats per joint (x, y, z, w, normalised, the
/// sign nearest the previous frame's, w >= 0 at the first frame), then 3 per translated joint.
class frame_encoder {
public:
    frame_encoder(std::size_t joints, std::vector<std::size_t> translated)
        : joints_(joints), translated_(std::move(translated)), previous_(joints * 4, 0.0f) {}

    std::size_t record_floats() const noexcept { return joints_ * 4 + translated_.size() * 3; }
    const std::vector<std::size_t>& translated() const noexcept { return translated_; }

    template <class T>
    void encode(std::span<const quat<T>> rotations, std::span<const vec3<T>> translations, float* out) {
        if (rotations.size() != joints_ || translations.size() != joints_)
            throw error("glTF writer", "pose has " + std::to_string(rotations.size()) + " rotations and " +
                                           std::to_string(translations.size()) + " translations, the skeleton " +
                                           std::to_string(joints_) + " joints");
        for (std::size_t j = 0; j < joints_; ++j) {
            Eigen::Vector4d q = rotations[j].coeffs().template cast<double>();  // x, y, z, w
            const double n = q.norm();
            if (!(n > 1e-12) || !std::isfinite(n))
                throw error("glTF writer", "frame " + std::to_string(frames_) + ": joint " + std::to_string(j) +
                                               " has no valid rotation");
            q /= n;
            const float* prev = previous_.data() + 4 * j;
            const double d = frames_ == 0 ? q[3]
                                          : q[0] * prev[0] + q[1] * prev[1] + q[2] * prev[2] + q[3] * prev[3];
            if (d < 0) q = -q;
            for (int k = 0; k < 4; ++k) out[4 * j + std::size_t(k)] = float(q[k]);
        }
        float* t = out + 4 * joints_;
        for (std::size_t k = 0; k < translated_.size(); ++k) {
            const vec3<T>& v = translations[translated_[k]];
            for (int a = 0; a < 3; ++a) {
                t[3 * k + std::size_t(a)] = float(v[a]);
                if (!std::isfinite(t[3 * k + std::size_t(a)]))
                    throw error("glTF writer", "frame " + std::to_string(frames_) + ": joint " +
                                                   std::to_string(translated_[k]) + " has a non-finite translation");
            }
        }
        // Only a frame that was encoded whole sets the signs the next one follows.
        std::copy(out, out + 4 * joints_, previous_.begin());
        ++frames_;
    }
    std::size_t frames() const noexcept { return frames_; }

private:
    std::size_t joints_;
    std::vector<std::size_t> translated_;
    std::vector<float> previous_;
    std::size_t frames_ = 0;
};

/// Where everything goes in the BIN chunk, and the JSON that says so.
struct glb_layout {
    std::size_t joints = 0, frames = 0, translated = 0;
    std::uint64_t times_offset = 0, ibm_offset = 0, rotations_offset = 0, translations_offset = 0;
    std::uint64_t bin_length = 0;
    std::string json;  // padded with spaces to a multiple of 4
    std::vector<std::vector<std::size_t>> skins;  // joints of each skin (root trees), IBMs in this order

    std::uint64_t bin_start() const noexcept { return 12 + 8 + json.size() + 8; }
    std::uint64_t total() const noexcept { return bin_start() + bin_length; }
};

inline float frame_time_of(std::size_t f, double frame_time) noexcept { return float(double(f) * frame_time); }

inline glb_layout make_layout(const skeleton& s, double frame_time, std::size_t frames,
                              const std::vector<std::size_t>& translated, const write_options& o) {
    using json = nlohmann::ordered_json;
    if (s.empty()) throw error("glTF writer", "the skeleton has no joints");
    glb_layout L;
    L.joints = s.size();
    L.frames = frames;
    L.translated = translated.size();
    const std::uint64_t n = frames, J = s.size(), T = translated.size();

    // The BIN chunk: times, inverse bind matrices, rotation blocks (joint order), translation blocks.
    const bool animated = frames > 0;
    std::uint64_t at = 0;
    L.times_offset = at, at += animated ? n * 4 : 0;
    if (o.skin) {
        std::vector<int> tree(s.size(), -1);
        for (std::size_t j = 0; j < s.size(); ++j) {
            if (s.parents[j] < 0) {
                tree[j] = int(L.skins.size());
                L.skins.emplace_back();
            } else {
                tree[j] = tree[std::size_t(s.parents[j])];
            }
            L.skins[std::size_t(tree[j])].push_back(j);
        }
    }
    L.ibm_offset = at, at += o.skin ? J * 64 : 0;
    L.rotations_offset = at, at += animated ? J * n * 16 : 0;
    L.translations_offset = at, at += animated ? T * n * 12 : 0;
    L.bin_length = at;

    json doc;
    json asset = {{"version", "2.0"}, {"generator", "story2motion"}};
    if (!o.copyright.empty()) asset["copyright"] = o.copyright;
    doc["asset"] = asset;
    if (!o.extras.is_null()) doc["extras"] = o.extras;
    doc["scene"] = 0;
    json roots = json::array();
    for (std::size_t r : roots_of(s)) roots.push_back(r);
    doc["scenes"] = json::array({{{"name", "scene"}, {"nodes", roots}}});

    std::vector<std::vector<std::size_t>> children(s.size());
    for (std::size_t j = 0; j < s.size(); ++j)
        if (s.parents[j] >= 0) children[std::size_t(s.parents[j])].push_back(j);
    json nodes = json::array();
    for (std::size_t j = 0; j < s.size(); ++j) {
        json node = {{"name", s.names[j]}};
        const vec3d& off = s.offsets[j];
        node["translation"] = {off.x(), off.y(), off.z()};
        if (!children[j].empty()) node["children"] = children[j];
        nodes.push_back(std::move(node));
    }
    doc["nodes"] = std::move(nodes);

    json views = json::array(), accessors = json::array();
    auto add_view = [&](std::uint64_t offset, std::uint64_t length) {
        views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}});
        return views.size() - 1;
    };
    auto add_accessor = [&](std::size_t view, std::uint64_t offset, std::uint64_t count, const char* type) {
        json a = {{"bufferView", view}, {"componentType", 5126}, {"count", count}, {"type", type}};
        if (offset) a["byteOffset"] = offset;
        accessors.push_back(std::move(a));
        return accessors.size() - 1;
    };

    if (o.skin) {
        const std::size_t v = add_view(L.ibm_offset, J * 64);
        json skins = json::array();
        std::uint64_t first = 0;
        for (const auto& joints : L.skins) {
            const std::size_t a = add_accessor(v, first * 64, joints.size(), "MAT4");
            first += joints.size();
            skins.push_back({{"name", s.names[joints[0]]}, {"inverseBindMatrices", a}, {"skeleton", joints[0]},
                             {"joints", joints}});
        }
        doc["skins"] = std::move(skins);
    }

    if (animated) {
        const std::size_t tv = add_view(L.times_offset, n * 4);
        const std::size_t times = add_accessor(tv, 0, n, "SCALAR");
        // The exact float values as doubles: readers compare min/max with the data.
        accessors[times]["min"] = {double(frame_time_of(0, frame_time))};
        accessors[times]["max"] = {double(frame_time_of(frames - 1, frame_time))};
        json channels = json::array(), samplers = json::array();
        auto add_channel = [&](std::size_t accessor, std::size_t node, const char* path) {
            samplers.push_back({{"input", times}, {"interpolation", "LINEAR"}, {"output", accessor}});
            channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", path}}}});
        };
        const std::size_t rv = add_view(L.rotations_offset, J * n * 16);
        for (std::size_t j = 0; j < s.size(); ++j) add_channel(add_accessor(rv, j * n * 16, n, "VEC4"), j, "rotation");
        if (T > 0) {
            const std::size_t pv = add_view(L.translations_offset, T * n * 12);
            for (std::size_t k = 0; k < translated.size(); ++k)
                add_channel(add_accessor(pv, k * n * 12, n, "VEC3"), translated[k], "translation");
        }
        doc["animations"] = json::array({{{"name", o.animation_name}, {"channels", channels}, {"samplers", samplers}}});
    }
    if (L.bin_length > 0) {
        doc["accessors"] = std::move(accessors);
        doc["bufferViews"] = std::move(views);
        doc["buffers"] = json::array({{{"byteLength", L.bin_length}}});
    }
    L.json = doc.dump();
    L.json.append((4 - L.json.size() % 4) % 4, ' ');
    if (L.total() > 0xFFFFFFFFull)
        throw error("glTF writer", "the file would be " + std::to_string(L.total()) +
                                       " bytes, over GLB's 4 GiB limit (write fewer frames per file)");
    return L;
}

inline void put_u32(std::byte* p, std::uint64_t v) noexcept {
    const auto u = std::uint32_t(v);
    std::memcpy(p, &u, 4);
}

/// Writes the file through `sink.write_at(offset, data, bytes)`, taking the spooled frames from
/// `source.read(float* records, frame count)` in order, `block` frames at a time.
template <class Source, class Sink>
void assemble(const glb_layout& L, const skeleton& s, double frame_time, std::size_t record_floats,
              std::size_t block_bytes, Source& source, Sink& sink, const std::string& name) {
    std::byte head[20];
    put_u32(head, glb_magic);
    put_u32(head + 4, 2);
    put_u32(head + 8, L.total());
    put_u32(head + 12, L.json.size());
    put_u32(head + 16, chunk_json);
    sink.write_at(0, head, sizeof head);
    sink.write_at(20, L.json.data(), L.json.size());
    if (L.bin_length == 0) return;
    std::byte bin_head[8];
    put_u32(bin_head, L.bin_length);
    put_u32(bin_head + 4, chunk_bin);
    const std::uint64_t base = L.bin_start();
    sink.write_at(base - 8, bin_head, sizeof bin_head);

    // Frames per block: a block of records plus one channel's slice of it within block_bytes.
    const std::size_t n = L.frames;
    const std::size_t block = std::max<std::size_t>(1, std::min(n ? n : 1, block_bytes / (record_floats * 4 + 16)));
    std::vector<float> slice(block * 4);  // one channel's values for one block; also times

    for (std::size_t f0 = 0; f0 < n; f0 += block) {
        const std::size_t b = std::min(block, n - f0);
        for (std::size_t i = 0; i < b; ++i) {
            slice[i] = frame_time_of(f0 + i, frame_time);
            const float prev = f0 + i > 0 ? frame_time_of(f0 + i - 1, frame_time) : -1.0f;
            if (!(slice[i] > prev))
                throw error(name, "frame " + std::to_string(f0 + i) + "'s time is not after the previous one in float "
                                  "precision (frame time too small for this many frames)");
        }
        sink.write_at(base + L.times_offset + f0 * 4, slice.data(), b * 4);
    }

    if (!L.skins.empty()) {
        // Rest pose: identity rotations, so each inverse bind matrix is a translation by minus the
        // joint's rest position (column-major).
        std::vector<vec3d> rest(s.size());
        for (std::size_t j = 0; j < s.size(); ++j)
            rest[j] = (s.parents[j] < 0 ? vec3d::Zero() : rest[std::size_t(s.parents[j])]) + s.offsets[j];
        std::uint64_t at = base + L.ibm_offset;
        for (const auto& joints : L.skins)
            for (std::size_t j : joints) {
                float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
                for (int a = 0; a < 3; ++a) m[12 + a] = float(-rest[j][a]);
                sink.write_at(at, m, sizeof m);
                at += sizeof m;
            }
    }

    // The transposition: frame-major records in, one contiguous block per channel out.
    std::vector<float> records(block * record_floats);
    for (std::size_t f0 = 0; f0 < n; f0 += block) {
        const std::size_t b = std::min(block, n - f0);
        source.read(records.data(), b);
        for (std::size_t j = 0; j < L.joints; ++j) {
            for (std::size_t i = 0; i < b; ++i) std::memcpy(&slice[4 * i], &records[i * record_floats + 4 * j], 16);
            sink.write_at(base + L.rotations_offset + (std::uint64_t(j) * n + f0) * 16, slice.data(), b * 16);
        }
        for (std::size_t k = 0; k < L.translated; ++k) {
            const std::size_t from = L.joints * 4 + 3 * k;
            for (std::size_t i = 0; i < b; ++i) std::memcpy(&slice[3 * i], &records[i * record_floats + from], 12);
            sink.write_at(base + L.translations_offset + (std::uint64_t(k) * n + f0) * 12, slice.data(), b * 12);
        }
    }
}

struct memory_sink {
    std::vector<std::byte>& out;
    void write_at(std::uint64_t offset, const void* data, std::size_t bytes) {
        std::memcpy(out.data() + offset, data, bytes);
    }
};

/// The output file under a temporary name beside `path` (io::atomic_output): commit() renames it, and
/// a sink that was not committed removes it. Writes may seek (the header is written last).
class file_sink {
public:
    explicit file_sink(const std::filesystem::path& path) : out_(path) {}

    void write_at(std::uint64_t offset, const void* data, std::size_t bytes) {
        std::ostream& s = out_.stream();
        if (offset != pos_ && !s.seekp(std::streamoff(offset))) throw error(out_.path().string(), "seek failed");
        s.write(static_cast<const char*>(data), std::streamsize(bytes));
        out_.check();
        pos_ = offset + bytes;
    }
    void commit() { out_.commit(); }

private:
    io::atomic_output out_;
    std::uint64_t pos_ = 0;
};

template <class T> struct clip_source {
    const basic_clip<T>& motion;
    frame_encoder& encoder;
    std::size_t next = 0;
    void read(float* out, std::size_t count) {
        const std::size_t rf = encoder.record_floats();
        for (std::size_t i = 0; i < count; ++i, ++next) {
            const auto p = motion.frame(next);
            encoder.encode<T>(p.rotations, p.translations, out + i * rf);
        }
    }
};

struct spool_source {
    std::FILE* f;
    std::size_t record_floats;
    const std::string& name;
    void read(float* out, std::size_t count) {
        if (std::fread(out, sizeof(float) * record_floats, count, f) != count)
            throw error(name, "cannot read back the spooled frames");
    }
};

template <class T>
void check_clip(const skeleton& s, const basic_clip<T>& c) {
    if (c.joint_count != s.size() && c.frame_count() > 0)
        throw error("glTF writer", "clip has " + std::to_string(c.joint_count) + " joints, the skeleton " +
                                       std::to_string(s.size()));
    if (!(c.frame_time > 0) || !std::isfinite(c.frame_time))
        throw error("glTF writer", "frame time must be positive");
}

}  // namespace detail

/// The whole file in memory.
template <class T>
std::vector<std::byte> write_glb(const skeleton& s, const basic_clip<T>& motion, const write_options& o = {}) {
    s.validate();
    detail::check_clip(s, motion);
    detail::frame_encoder enc(s.size(), detail::checked_translated(s, o, moving_translations(s, motion)));
    const auto L = detail::make_layout(s, motion.frame_time, motion.frame_count(), enc.translated(), o);
    std::vector<std::byte> out(std::size_t(L.total()));
    detail::memory_sink sink{out};
    detail::clip_source<T> src{motion, enc};
    detail::assemble(L, s, motion.frame_time, enc.record_floats(), o.block_bytes, src, sink, "glTF writer");
    return out;
}

/// Writes the file atomically (a failure leaves nothing under `path`), without a copy of it in memory.
template <class T>
void write_glb_file(const std::filesystem::path& path, const skeleton& s, const basic_clip<T>& motion,
                    const write_options& o = {}) {
    s.validate();
    detail::check_clip(s, motion);
    detail::frame_encoder enc(s.size(), detail::checked_translated(s, o, moving_translations(s, motion)));
    const auto L = detail::make_layout(s, motion.frame_time, motion.frame_count(), enc.translated(), o);
    detail::file_sink sink(path);
    detail::clip_source<T> src{motion, enc};
    detail::assemble(L, s, motion.frame_time, enc.record_floats(), o.block_bytes, src, sink, path.string());
    sink.commit();
}

/// Streams a motion of any length into a GLB with bounded memory: add_frame() appends one pose to a
/// spool file (std::tmpfile(), or `spool_path`, removed afterwards); finish() writes the GLB. Keeps a
/// copy of the skeleton. Spooled frames are floats: 16 bytes per joint and 12 per translated joint.
class glb_stream_writer {
public:
    glb_stream_writer(const skeleton& s, double frame_time, write_options o = {},
                      const std::filesystem::path& spool_path = {})
        : skel_(s), frame_time_(frame_time), opt_(std::move(o)),
          encoder_(s.size(), detail::checked_translated(s, opt_, detail::roots_of(s))), spool_path_(spool_path) {
        s.validate();
        if (!(frame_time > 0) || !std::isfinite(frame_time)) throw error("glTF writer", "frame time must be positive");
        spool_name_ = spool_path.empty() ? std::string("glTF spool (temporary file)") : spool_path.string();
        spool_ = spool_path.empty() ? std::tmpfile() : std::fopen(spool_path.string().c_str(), "w+b");
        if (!spool_) throw error(spool_name_, std::string("cannot create: ") + std::strerror(errno));
        record_.resize(encoder_.record_floats());
    }
    ~glb_stream_writer() { close_spool(); }
    glb_stream_writer(const glb_stream_writer&) = delete;
    glb_stream_writer& operator=(const glb_stream_writer&) = delete;

    /// One pose: every joint's local rotation and translation (meters), in joint order.
    template <class T> void add_frame(std::span<const quat<T>> rotations, std::span<const vec3<T>> translations) {
        if (!spool_) throw error("glTF writer", "add_frame() after finish()");
        encoder_.encode<T>(rotations, translations, record_.data());
        if (std::fwrite(record_.data(), sizeof(float), record_.size(), spool_) != record_.size())
            throw error(spool_name_, "write failed (disk full?)");
    }
    template <class T> void add_frame(pose_view<T> p) { add_frame<T>(p.rotations, p.translations); }
    template <class T> void add_frame(const pose<T>& p) { add_frame<T>(p.rotations, p.translations); }

    std::size_t frame_count() const noexcept { return encoder_.frames(); }

    /// Writes the GLB atomically to `path` and closes the spool.
    void finish(const std::filesystem::path& path) {
        const auto L = prepare();
        detail::file_sink sink(path);
        detail::spool_source src{spool_, encoder_.record_floats(), spool_name_};
        detail::assemble(L, skel_, frame_time_, encoder_.record_floats(), opt_.block_bytes, src, sink, path.string());
        sink.commit();
        close_spool();
    }
    /// The GLB in memory (for tests and small motions).
    std::vector<std::byte> finish() {
        const auto L = prepare();
        std::vector<std::byte> out(std::size_t(L.total()));
        detail::memory_sink sink{out};
        detail::spool_source src{spool_, encoder_.record_floats(), spool_name_};
        detail::assemble(L, skel_, frame_time_, encoder_.record_floats(), opt_.block_bytes, src, sink, "glTF writer");
        close_spool();
        return out;
    }

private:
    skeleton skel_;
    double frame_time_;
    write_options opt_;
    detail::frame_encoder encoder_;
    std::filesystem::path spool_path_;
    std::string spool_name_;
    std::FILE* spool_ = nullptr;
    std::vector<float> record_;

    detail::glb_layout prepare() {
        if (!spool_) throw error("glTF writer", "finish() called twice");
        if (std::fflush(spool_) != 0 || std::ferror(spool_)) throw error(spool_name_, "write failed (disk full?)");
        std::rewind(spool_);
        return detail::make_layout(skel_, frame_time_, encoder_.frames(), encoder_.translated(), opt_);
    }
    void close_spool() noexcept {
        if (!spool_) return;
        std::fclose(spool_);
        spool_ = nullptr;
        if (!spool_path_.empty()) {
            std::error_code ignore;
            std::filesystem::remove(spool_path_, ignore);
        }
    }
};

}  // namespace s2m::gltf
