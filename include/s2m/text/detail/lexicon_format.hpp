// Internals of the lexicon file (.s2mlex): constants, CRC-32, a bounds-checked varint cursor and the
// WordNet 3.0 lexicographer files. The layout is documented in s2m/text/lexicon.hpp.
#pragma once

#include <s2m/core/error.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace s2m::lexicon_format {

inline constexpr char magic[8] = {'S', '2', 'M', 'L', 'X', '\r', '\n', '\x1a'};
inline constexpr std::uint32_t version = 1;
inline constexpr std::size_t header_size = 32;
inline constexpr std::size_t max_word_length = 255;
inline constexpr std::size_t max_synset_words = 32;

namespace detail {
// Slicing-by-8 tables: crc_tables[0] is the usual byte table, [k] advances k more zero bytes.
inline constexpr std::array<std::array<std::uint32_t, 256>, 8> crc_tables = [] {
    std::array<std::array<std::uint32_t, 256>, 8> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
        std::uint32_t c = i;
        for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
        t[0][i] = c;
    }
    for (std::size_t k = 1; k < 8; ++k)
        for (std::size_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xFF];
    return t;
}();

inline std::uint32_t load_le32(const char* p) noexcept {
    return std::uint32_t(std::uint8_t(p[0])) | std::uint32_t(std::uint8_t(p[1])) << 8 |
           std::uint32_t(std::uint8_t(p[2])) << 16 | std::uint32_t(std::uint8_t(p[3])) << 24;
}
}  // namespace detail

/// CRC-32 as zlib (and Python's zlib.crc32) computes it.
inline std::uint32_t crc32(std::string_view bytes) noexcept {
    const auto& t = detail::crc_tables;
    std::uint32_t c = 0xFFFFFFFFu;
    const char* p = bytes.data();
    std::size_t n = bytes.size();
    for (; n >= 8; n -= 8, p += 8) {
        const std::uint32_t lo = c ^ detail::load_le32(p), hi = detail::load_le32(p + 4);
        c = t[7][lo & 0xFF] ^ t[6][(lo >> 8) & 0xFF] ^ t[5][(lo >> 16) & 0xFF] ^ t[4][lo >> 24] ^
            t[3][hi & 0xFF] ^ t[2][(hi >> 8) & 0xFF] ^ t[1][(hi >> 16) & 0xFF] ^ t[0][hi >> 24];
    }
    for (; n > 0; --n, ++p) c = t[0][(c ^ std::uint8_t(*p)) & 0xFF] ^ (c >> 8);
    return c ^ 0xFFFFFFFFu;
}

inline std::uint32_t get_u32(std::string_view b, std::size_t at) noexcept {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | std::uint8_t(b[at + std::size_t(i)]);
    return v;
}
inline std::uint64_t get_u64(std::string_view b, std::size_t at) noexcept {
    return std::uint64_t(get_u32(b, at)) | (std::uint64_t(get_u32(b, at + 4)) << 32);
}

/// WordNet 3.0's lexicographer files (its `lexnames`): name and part of speech (0 noun, 1 verb,
/// 2 adjective, 3 adverb).
struct lexfile_info {
    std::string_view name;
    std::uint8_t pos;
};
inline constexpr std::array<lexfile_info, 45> lexfiles = {{
    {"adj.all", 2},           {"adj.pert", 2},        {"adv.all", 3},           {"noun.Tops", 0},
    {"noun.act", 0},          {"noun.animal", 0},     {"noun.artifact", 0},     {"noun.attribute", 0},
    {"noun.body", 0},         {"noun.cognition", 0},  {"noun.communication", 0}, {"noun.event", 0},
    {"noun.feeling", 0},      {"noun.food", 0},       {"noun.group", 0},        {"noun.location", 0},
    {"noun.motive", 0},       {"noun.object", 0},     {"noun.person", 0},       {"noun.phenomenon", 0},
    {"noun.plant", 0},        {"noun.possession", 0}, {"noun.process", 0},      {"noun.quantity", 0},
    {"noun.relation", 0},     {"noun.shape", 0},      {"noun.state", 0},        {"noun.substance", 0},
    {"noun.time", 0},         {"verb.body", 1},       {"verb.change", 1},       {"verb.cognition", 1},
    {"verb.communication", 1}, {"verb.competition", 1}, {"verb.consumption", 1}, {"verb.contact", 1},
    {"verb.creation", 1},     {"verb.emotion", 1},    {"verb.motion", 1},       {"verb.perception", 1},
    {"verb.possession", 1},   {"verb.social", 1},     {"verb.stative", 1},      {"verb.weather", 1},
    {"adj.ppl", 2},
}};

/// A section tag as text, with odd bytes escaped.
inline std::string printable_tag(std::string_view tag) {
    std::string s;
    for (const char c : tag) {
        if (c >= 0x20 && c < 0x7F) {
            s += c;
        } else {
            static constexpr char hex[] = "0123456789abcdef";
            s += "\\x";
            s += hex[std::uint8_t(c) >> 4];
            s += hex[std::uint8_t(c) & 15];
        }
    }
    return s;
}

/// Reads one section's bytes; every read is bounds-checked and a failure names the byte offset in
/// the whole file.
class cursor {
public:
    cursor(std::string_view file, std::size_t begin, std::size_t end, std::string_view source, std::string_view tag)
        : b_(file), at_(begin), end_(end), src_(source), tag_(tag) {}

    std::size_t offset() const noexcept { return at_; }
    std::size_t remaining() const noexcept { return end_ - at_; }
    bool at_end() const noexcept { return at_ == end_; }

    std::uint8_t byte() {
        if (at_ == end_) ends_inside();
        return std::uint8_t(b_[at_++]);
    }

    /// An unsigned LEB128 number of at most 32 bits (5 bytes).
    std::uint32_t varint() {
        const std::size_t start = at_;
        std::uint64_t v = 0;
        for (int shift = 0;; shift += 7) {
            if (at_ == end_) ends_inside();
            const std::uint8_t c = std::uint8_t(b_[at_++]);
            v |= std::uint64_t(c & 0x7F) << shift;
            if (!(c & 0x80)) break;
            if (shift == 28) fail(start, "bad number (more than 5 bytes)");
        }
        if (v > 0xFFFFFFFFu) fail(start, "bad number (over 32 bits)");
        return std::uint32_t(v);
    }

    std::string_view bytes(std::size_t n) {
        if (n > remaining()) {
            at_ = end_;
            ends_inside();
        }
        const std::string_view s = b_.substr(at_, n);
        at_ += n;
        return s;
    }

    [[noreturn]] void fail(std::size_t offset, std::string what) const {
        throw error::at_offset(src_, offset, std::move(what));
    }

private:
    [[noreturn]] void ends_inside() const {
        fail(end_, "the " + std::string(tag_) + " section ends inside a record");
    }

    std::string_view b_;
    std::size_t at_, end_;
    std::string_view src_, tag_;
};

}  // namespace s2m::lexicon_format
