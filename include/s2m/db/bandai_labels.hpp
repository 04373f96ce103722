// What the Bandai Namco Research Motion Dataset's labels mean (its README, "What the labels mean"),
// and its file names `dataset-N_{content}_{style}_{id}`. The text of a clip is what the text
// encoder reads: the content's meaning, then the style's.
#pragma once

#include <s2m/core/clip.hpp>

#include <array>
#include <span>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace s2m::bandai {

inline constexpr std::array<std::pair<std::string_view, std::string_view>, 25> content_meanings{{
    {"walk", "walk"},
    {"run", "run"},
    {"dash", "dash, sprint"},
    {"walk-back", "walk backwards"},
    {"walk-left", "side-step to the left"},
    {"walk-right", "side-step to the right"},
    {"walk-turn-left", "walk along a turn to the left"},
    {"walk-turn-right", "walk along a turn to the right"},
    {"bow", "bow, bend forward at the waist"},
    {"bye", "wave goodbye with one hand, arm out to the side"},
    {"byebye", "wave goodbye with both hands up by the head, then one"},
    {"guide", "show the way, guide: one arm up, the other pointing out to the side and forward"},
    {"respond", "raise one arm high, as when answering a call"},
    {"call", "cup both hands round the mouth and call out, then beckon"},
    {"punch", "punch"},
    {"kick", "kick"},
    {"slash", "a sword-like slashing swing"},
    {"dance-short", "a short dance"},
    {"dance-long", "a long dance"},
    {"wave-both-hands", "wave both hands"},
    {"wave-left-hand", "wave the left hand"},
    {"wave-right-hand", "wave the right hand"},
    {"raise-up-both-hands", "raise up both hands"},
    {"raise-up-left-hand", "raise up the left hand"},
    {"raise-up-right-hand", "raise up the right hand"},
}};

inline constexpr std::array<std::pair<std::string_view, std::string_view>, 19> style_meanings{{
    {"normal", "normal"},
    {"happy", "happy"},
    {"sad", "sad"},
    {"angry", "angry"},
    {"proud", "proud"},
    {"not-confident", "not confident, timid"},
    {"masculinity", "masculine"},
    {"masculine", "masculine"},
    {"feminine", "feminine"},
    {"childish", "childish"},
    {"youthful", "youthful"},
    {"old", "old, elderly"},
    {"elderly", "elderly, old"},
    {"tired", "tired, exhausted"},
    {"exhausted", "exhausted, tired"},
    {"active", "active, energetic"},
    {"musical", "musical, theatrical, like a stage musical"},
    {"giant", "giant: heavy, large and slow"},
    {"chimpira", "chimpira: a swaggering small-time thug"},
}};

inline std::optional<std::string_view> meaning(std::string_view label, bool content) {
    const auto& table = content ? std::span(content_meanings.data(), content_meanings.size())
                                : std::span(style_meanings.data(), style_meanings.size());
    for (const auto& [k, v] : table)
        if (k == label) return v;
    return std::nullopt;
}

/// Labels from a Bandai file stem, `dataset-1_walk-back_not-confident_002`; nullopt when the stem
/// does not have that form or names a content or style the dataset does not have.
inline std::optional<clip_labels> labels_from_name(std::string_view stem) {
    if (stem.substr(0, 8) != "dataset-") return std::nullopt;
    const auto a = stem.find('_');
    if (a == std::string_view::npos) return std::nullopt;
    const auto b = stem.find('_', a + 1);
    if (b == std::string_view::npos) return std::nullopt;
    const auto c = stem.find('_', b + 1);
    if (c == std::string_view::npos || stem.find('_', c + 1) != std::string_view::npos) return std::nullopt;
    const std::string_view content = stem.substr(a + 1, b - a - 1), style = stem.substr(b + 1, c - b - 1);
    const auto cm = meaning(content, true), sm = meaning(style, false);
    if (!cm || !sm) return std::nullopt;
    clip_labels l;
    l.content = std::string(content);
    l.style = std::string(style);
    l.text = std::string(*cm) + "; style: " + std::string(*sm);
    return l;
}

/// The take id of a Bandai stem (the number after the last '_'), or -1.
inline int take_id(std::string_view stem) {
    const auto p = stem.rfind('_');
    if (p == std::string_view::npos || p + 1 >= stem.size()) return -1;
    int id = 0;
    for (char ch : stem.substr(p + 1)) {
        if (ch < '0' || ch > '9') return -1;
        id = id * 10 + (ch - '0');
    }
    return id;
}

enum class split { train, test_repeat, test_unseen_style };

/// The split every model and every score uses (data README): "unseen style" = every take in the
/// style youthful or musical; "repeat takes" = ds2 takes whose id is a multiple of 10 and ds1 takes
/// with id 002; everything else is train (validation is drawn from it). nullopt for a non-Bandai name.
inline std::optional<split> split_of(std::string_view stem) {
    const auto labels = labels_from_name(stem);
    const int id = take_id(stem);
    if (!labels || id < 0) return std::nullopt;
    if (labels->style == "youthful" || labels->style == "musical") return split::test_unseen_style;
    if (stem.substr(0, 10) == "dataset-2_" && id % 10 == 0) return split::test_repeat;
    if (stem.substr(0, 10) == "dataset-1_" && id == 2) return split::test_repeat;
    return split::train;
}

}  // namespace s2m::bandai
