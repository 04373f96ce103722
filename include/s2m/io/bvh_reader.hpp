// BVH reader: any channel order, 3- and 6-channel joints (any subset of the six), End Sites,
// several ROOTs, CRLF, tabs, scientific notation, numbers such as ".0083333", any frame rate.
//
// Conventions: a joint's local transform is T(translation) * R, where the translation is the
// joint's position channels where it has them (replacing the OFFSET, as the Bandai and CMU files
// and most exporters intend) and its OFFSET otherwise, and R is the product of its rotation
// channels in file order (see euler.hpp). Lengths are converted to meters at this boundary; the
// document remembers the file unit so that writing gives the same numbers back.
//
// Errors are s2m::error with WHERE = `file:line`, e.g. `take.bvh:212: expected 132 values, found 130`.
// The reader never allocates more than the input can fill, so a hostile "Frames: 999999999" or a
// deep nesting costs nothing; it is fuzzed (tests/fuzz).
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/core/euler.hpp>
#include <s2m/io/bvh_document.hpp>
#include <s2m/io/detail/numbers.hpp>
#include <s2m/io/detail/text_cursor.hpp>
#include <s2m/io/file.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace s2m::bvh {

struct read_options {
    /// Meters per file unit (0.01 for centimeters). 0 = guess from the skeleton's size, see
    /// guess_meters_per_unit().
    double meters_per_unit = 0.0;
    /// Sanity limits: inputs beyond them are rejected with an error, not attempted.
    std::size_t max_joints = 4096;
    std::size_t max_frames = 100'000'000;
};

/// A guess of the file's length unit from the rest pose's size: of meters, centimeters,
/// millimeters, inches and CMU's ASF unit (1/0.45 inch, used by the CMU BVH conversions), the one
/// that makes the skeleton's largest extent closest to 1.7 m. Override it when you know better.
inline double guess_meters_per_unit(const skeleton& file_units) {
    std::vector<vec3d> p(file_units.size());
    vec3d lo = vec3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    auto grow = [&](const vec3d& v) { lo = lo.cwiseMin(v), hi = hi.cwiseMax(v); };
    for (std::size_t j = 0; j < file_units.size(); ++j) {
        const int parent = file_units.parents[j];
        p[j] = (parent < 0 ? vec3d::Zero() : p[std::size_t(parent)]) + file_units.offsets[j];
        if (parent >= 0 || file_units.size() == 1) grow(p[j]);  // roots' offsets are placement, not size
        if (file_units.end_sites[j]) grow(p[j] + *file_units.end_sites[j]);
    }
    const double extent = (hi - lo).maxCoeff();
    if (!(extent > 0) || !std::isfinite(extent)) return 1.0;
    constexpr double candidates[] = {1.0, 0.01, 0.001, 0.0254, 0.0254 / 0.45};
    double best = 1.0, best_d = std::numeric_limits<double>::infinity();
    for (double c : candidates) {
        const double d = std::abs(std::log(extent * c / 1.7));
        if (d < best_d) best_d = d, best = c;
    }
    return best;
}

namespace detail {

inline bool iequals(std::string_view a, std::string_view b) noexcept {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return (x | 0x20) == (y | 0x20); });
}

class reader {
public:
    reader(std::string_view text, std::string_view source, const read_options& o)
        : text_(text), cur_(text, source), opt_(o) {}

    document run() {
        check_text();
        read_hierarchy();
        read_motion();
        return std::move(doc_);
    }

private:
    using cursor = s2m::detail::text_cursor;

    std::string_view text_;
    cursor cur_;
    read_options opt_;
    document doc_;
    std::vector<std::size_t> joint_line_;  // where each joint was declared, for messages

    [[noreturn]] void fail(std::string what) const { throw cur_.fail(std::move(what)); }
    [[noreturn]] void fail_at(std::size_t line, std::string what) const { throw cur_.fail_at(line, std::move(what)); }

    static std::string quoted(std::string_view tok) { return "'" + s2m::detail::printable(tok) + "'"; }

    void check_text() {
        if (const void* nul = std::memchr(text_.data(), 0, text_.size())) {
            const auto at = std::size_t(static_cast<const char*>(nul) - text_.data());
            const auto line = 1 + std::size_t(std::count(text_.begin(), text_.begin() + std::ptrdiff_t(at), '\n'));
            fail_at(line, "binary data (a NUL byte); not a BVH text file");
        }
    }

    std::string_view expect_token(std::string_view what) {
        std::string_view t = cur_.token();
        if (t.empty()) fail("unexpected end of file; expected " + std::string(what));
        return t;
    }

    double expect_number(std::string_view what) {
        const std::string_view t = cur_.token();
        if (t.empty()) fail("unexpected end of file; expected " + std::string(what));
        double v = 0;
        if (!s2m::detail::parse_double(t, v)) fail("expected " + std::string(what) + ", found " + quoted(t));
        return v;
    }

    void read_hierarchy() {
        const std::string_view first = cur_.token();
        if (first.empty()) fail("empty file; expected 'HIERARCHY'");
        if (!iequals(first, "HIERARCHY")) fail("expected 'HIERARCHY', found " + quoted(first));

        struct open_joint {
            std::size_t index;
            bool has_offset = false;
            bool has_channels = false;
        };
        std::vector<open_joint> stack;
        skeleton& s = doc_.skel;
        bool after_channels = false;  // for a clearer message when CHANNELS' count is too small

        for (;;) {
            const std::string_view tok = cur_.token();
            if (tok.empty()) {
                if (!stack.empty())
                    fail("unexpected end of file: " + std::to_string(stack.size()) + " unclosed '{' (joint '" +
                         s.names[stack.back().index] + "')");
                fail("unexpected end of file; expected 'MOTION'");
            }
            const bool was_after_channels = after_channels;
            after_channels = false;

            if (iequals(tok, "ROOT") || iequals(tok, "JOINT")) {
                const bool root = iequals(tok, "ROOT");
                if (root && !stack.empty()) fail("'ROOT' inside joint '" + s.names[stack.back().index] + "'");
                if (!root && stack.empty()) fail("'JOINT' outside any ROOT");
                if (s.size() >= opt_.max_joints)
                    fail("more than " + std::to_string(opt_.max_joints) + " joints");
                std::string_view name = cur_.rest_of_line();
                bool brace_on_line = false;
                if (!name.empty() && name.back() == '{') {
                    name.remove_suffix(1);
                    while (!name.empty() && s2m::detail::is_space(name.back())) name.remove_suffix(1);
                    brace_on_line = true;
                }
                if (name.empty()) fail("missing joint name after " + quoted(tok));
                // A brace in a name would be read back as the joint's block (the writer cannot quote it).
                if (name.find_first_of("{}") != std::string_view::npos) fail("joint name " + quoted(name) + " contains a brace");
                if (auto prev = s.find(name))
                    fail("duplicate joint name " + quoted(name) + " (first at line " +
                         std::to_string(joint_line_[*prev]) + ")");
                const std::size_t line = cur_.line();
                if (!brace_on_line) {
                    const std::string_view b = expect_token("'{'");
                    if (b != "{") fail("expected '{' after joint " + quoted(name) + ", found " + quoted(b));
                }
                const int parent = stack.empty() ? -1 : int(stack.back().index);
                stack.push_back({s.add_joint(std::string(name), parent, vec3d::Zero())});
                doc_.channels.emplace_back();
                joint_line_.push_back(line);
            } else if (iequals(tok, "End")) {
                if (stack.empty()) fail("'End Site' outside any joint");
                const std::string_view site = expect_token("'Site'");
                if (!iequals(site, "Site")) fail("expected 'Site' after 'End', found " + quoted(site));
                const std::string_view b = expect_token("'{'");
                if (b != "{") fail("expected '{' after 'End Site', found " + quoted(b));
                const std::string_view off = expect_token("'OFFSET'");
                if (!iequals(off, "OFFSET")) fail("expected 'OFFSET' in End Site, found " + quoted(off));
                vec3d v;
                for (int k = 0; k < 3; ++k) v[k] = expect_number("an OFFSET value");
                const std::string_view e = expect_token("'}'");
                if (e != "}") fail("expected '}' closing End Site, found " + quoted(e));
                auto& site_slot = s.end_sites[stack.back().index];
                if (site_slot) fail("second End Site in joint '" + s.names[stack.back().index] + "'");
                site_slot = v;
            } else if (iequals(tok, "OFFSET")) {
                if (stack.empty()) fail("'OFFSET' outside any joint");
                auto& j = stack.back();
                if (j.has_offset) fail("second OFFSET in joint '" + s.names[j.index] + "'");
                for (int k = 0; k < 3; ++k) s.offsets[j.index][k] = expect_number("an OFFSET value");
                j.has_offset = true;
            } else if (iequals(tok, "CHANNELS")) {
                if (stack.empty()) fail("'CHANNELS' outside any joint");
                auto& j = stack.back();
                if (j.has_channels) fail("second CHANNELS in joint '" + s.names[j.index] + "'");
                const std::string_view count_tok = expect_token("a channel count");
                long long n = 0;
                if (!s2m::detail::parse_integer(count_tok, n)) fail("expected a channel count, found " + quoted(count_tok));
                if (n < 0 || n > 6) fail("channel count must be 0 to 6, found " + std::to_string(n));
                auto& list = doc_.channels[j.index].list;
                for (long long k = 0; k < n; ++k) {
                    const std::string_view c = expect_token("a channel name");
                    const auto ch = parse_channel(c);
                    if (!ch)
                        fail("CHANNELS " + std::to_string(n) + " lists " + std::to_string(k) +
                             " channel names, then " + quoted(c));
                    if (std::find(list.begin(), list.end(), *ch) != list.end())
                        fail("channel " + quoted(c) + " listed twice");
                    list.push_back(*ch);
                }
                j.has_channels = true;
                after_channels = true;
            } else if (tok == "}") {
                if (stack.empty()) fail("unbalanced '}'");
                const auto& j = stack.back();
                if (!j.has_offset) fail_at(joint_line_[j.index], "joint '" + s.names[j.index] + "' has no OFFSET");
                stack.pop_back();
            } else if (tok == "{") {
                fail("unexpected '{'");
            } else if (iequals(tok, "MOTION")) {
                if (!stack.empty())
                    fail("'MOTION' before the hierarchy is closed (" + std::to_string(stack.size()) + " unclosed '{')");
                if (s.empty()) fail("no ROOT joint before 'MOTION'");
                return;
            } else if (was_after_channels && parse_channel(tok)) {
                fail("more channel names than the CHANNELS count (" + quoted(tok) + ")");
            } else {
                fail("unknown keyword " + quoted(tok));
            }
        }
    }

    // Per joint, where its channels sit in a frame row.
    struct joint_slots {
        int position[3] = {-1, -1, -1};
        std::uint8_t rotation_count = 0;
        axis rotation_axis[3]{};
        std::uint16_t rotation_index[3]{};
    };

    /// The value after a `key:` token, which may also be glued to it ("Frames:1901"). `tok` is the
    /// token that should start with the key; `header` names the whole header in messages.
    std::string_view value_after(std::string_view tok, std::string_view key, std::string_view header,
                                 std::string_view value_name) {
        if (iequals(tok, key)) return expect_token(value_name);
        if (tok.size() > key.size() && iequals(tok.substr(0, key.size()), key)) return tok.substr(key.size());
        fail("expected '" + std::string(header) + "', found " + quoted(tok));
    }

    void read_motion() {
        const std::string_view count_tok = value_after(expect_token("'Frames:'"), "Frames:", "Frames:", "a frame count");
        long long frames = 0;
        if (!s2m::detail::parse_integer(count_tok, frames)) fail("expected a frame count, found " + quoted(count_tok));
        if (frames < 0) fail("frame count must not be negative, found " + std::to_string(frames));
        if (std::size_t(frames) > opt_.max_frames) fail("more than " + std::to_string(opt_.max_frames) + " frames");

        const std::string_view frame_tok = expect_token("'Frame Time:'");
        if (!iequals(frame_tok, "Frame")) fail("expected 'Frame Time:', found " + quoted(frame_tok));
        const std::string_view time_tok = value_after(expect_token("'Time:'"), "Time:", "Frame Time:", "a frame time");
        double frame_time = 0;
        if (!s2m::detail::parse_double(time_tok, frame_time)) fail("expected a frame time, found " + quoted(time_tok));
        if (!(frame_time > 0)) fail("frame time must be positive, found " + s2m::detail::printable(time_tok));
        cur_.next_line();  // the rest of the Frame Time line

        skeleton& s = doc_.skel;
        const std::size_t joints = s.size();

        // Units: guessed (or given) from the file-unit skeleton, then everything in meters.
        doc_.meters_per_unit = opt_.meters_per_unit > 0 ? opt_.meters_per_unit : guess_meters_per_unit(s);
        const double unit = doc_.meters_per_unit;
        for (auto& o : s.offsets) o *= unit;
        for (auto& e : s.end_sites)
            if (e) *e *= unit;

        std::vector<joint_slots> slots(joints);
        std::size_t width = 0;
        for (std::size_t j = 0; j < joints; ++j) {
            for (channel c : doc_.channels[j].list) {
                auto& sl = slots[j];
                if (is_position(c)) {
                    sl.position[int(channel_axis(c))] = int(width);
                } else {
                    sl.rotation_axis[sl.rotation_count] = channel_axis(c);
                    sl.rotation_index[sl.rotation_count] = std::uint16_t(width);
                    ++sl.rotation_count;
                }
                ++width;
            }
        }

        clip& m = doc_.motion;
        m.frame_time = frame_time;
        m.joint_count = joints;
        // Never reserve more than the rest of the text can hold (each value takes >= 2 bytes).
        const std::size_t fit = width ? cur_.remaining() / (2 * width) + 1 : std::size_t(frames);
        const std::size_t reserve = std::min<std::size_t>(std::size_t(frames), fit);
        m.rotations.reserve(reserve * joints);
        m.translations.reserve(reserve * joints);

        std::vector<double> row(width);
        for (long long f = 0; f < frames; ++f) {
            if (width > 0) {
                // Skip blank lines, then the row is one line.
                std::string_view line;
                std::size_t line_no = 0;
                do {
                    if (cur_.at_end())
                        fail("unexpected end of file: expected " + std::to_string(frames) + " frames, found " +
                             std::to_string(f));
                    line_no = cur_.line();
                    line = cur_.next_line();
                } while (is_blank(line));
                parse_row(line, line_no, row);
            }
            for (std::size_t j = 0; j < joints; ++j) {
                const auto& sl = slots[j];
                vec3d tr = s.offsets[j];
                for (int k = 0; k < 3; ++k)
                    if (sl.position[k] >= 0) tr[k] = row[std::size_t(sl.position[k])] * unit;
                quatd q = quatd::Identity();
                for (std::uint8_t k = 0; k < sl.rotation_count; ++k)
                    q = q * axis_rotation(sl.rotation_axis[k], degrees_to_radians(row[sl.rotation_index[k]]));
                m.rotations.push_back(q);
                m.translations.push_back(tr);
            }
        }
        // Only whitespace may follow the last row.
        if (cur_.skip_whitespace())
            fail("more frame rows than 'Frames: " + std::to_string(frames) + "' declares");
    }

    static bool is_blank(std::string_view line) noexcept {
        return std::all_of(line.begin(), line.end(), [](char c) { return s2m::detail::is_space(c); });
    }

    void parse_row(std::string_view line, std::size_t line_no, std::vector<double>& row) const {
        const char* p = line.data();
        const char* end = p + line.size();
        std::size_t n = 0;
        const std::size_t want = row.size();
        for (;;) {
            while (p != end && s2m::detail::is_space(*p)) ++p;
            if (p == end) break;
            double v;
            const char* q = s2m::detail::parse_double(p, end, v);
            if (!q || (q != end && !s2m::detail::is_space(*q))) {
                const char* e = p;
                while (e != end && !s2m::detail::is_space(*e)) ++e;
                fail_at(line_no, "value " + std::to_string(n + 1) + ": expected a number, found " +
                                     quoted(std::string_view(p, std::size_t(e - p))));
            }
            if (n < want) row[n] = v;
            ++n;
            p = q;
        }
        if (n != want)
            fail_at(line_no, "expected " + std::to_string(want) + " values, found " + std::to_string(n));
    }
};

}  // namespace detail

/// Reads BVH text. `source` names the input in error messages (usually the file name).
inline document read(std::string_view text, std::string_view source = "<memory>", const read_options& options = {}) {
    return detail::reader(text, source, options).run();
}

/// Reads a BVH file; the clip is named after the file's stem.
inline document read_file(const std::filesystem::path& path, const read_options& options = {}) {
    const io::mapped_file file(path);
    document d = read(file.text(), path.string(), options);
    d.motion.name = path.stem().string();
    return d;
}

}  // namespace s2m::bvh
