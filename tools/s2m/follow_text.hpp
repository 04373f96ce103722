// `s2m follow --text`: the locomotion clips an action text fits best (its manner and style), by the
// embedded lexical encoder: the manners and styles of the top-K1 clips, every take of them. Falls back to every locomotion clip, with a warning, when the text fits
// none of them.
#pragma once

#include "data_files.hpp"

#include <s2m/db/motion_database.hpp>
#include <s2m/retrieve/text_match.hpp>
#include <s2m/text/lexical_encoder.hpp>
#include <s2m/text/lexicon.hpp>

#include <algorithm>
#include <string>
#include <vector>

namespace s2m::cli {

inline std::vector<std::uint32_t> narrow_by_text(const motion_database& db, const std::vector<std::uint32_t>& locomotion,
                                                 const std::string& text, std::vector<std::string>& warnings,
                                                 std::size_t k1 = 16, float min_similarity = 0.1f,
                                                 float keep_ratio = 0.95f) {
    const lexicon lex = lexicon::load(data_file("lexicon.s2mlex"));
    const lexical_encoder enc(lex);
    const text_matcher match(enc, db);
    const std::vector<float> score = match.scores(text);
    std::vector<std::uint32_t> ranked = locomotion;
    std::stable_sort(ranked.begin(), ranked.end(), [&](std::uint32_t a, std::uint32_t b) { return score[a] > score[b]; });
    if (ranked.empty() || score[ranked.front()] < min_similarity) {
        warnings.push_back("--text '" + text + "' fits no locomotion clip (best similarity " +
                           std::to_string(ranked.empty() ? 0.0f : score[ranked.front()]) +
                           "): following with every locomotion clip");
        return locomotion;
    }
    // The top K1 clips name the manners (contents) and styles wanted; walking brings its turning
    // takes along (their texts say "walk along a turn", which a plain "walk" fits less), so the
    // character can still follow a bend in the chosen style.
    // Clips close to the best (within `keep_ratio` of its score) and at most K1 of them.
    std::size_t n = 1;
    while (n < std::min(ranked.size(), k1) && score[ranked[n]] >= keep_ratio * score[ranked.front()]) ++n;
    ranked.resize(n);
    auto family = [](const std::string& content) { return content.rfind("walk", 0) == 0 ? std::string("walk") : content; };
    std::vector<std::string> families, styles;
    for (auto c : ranked) {
        const auto& l = db.clips[c].labels;
        if (std::find(families.begin(), families.end(), family(l.content)) == families.end()) families.push_back(family(l.content));
        if (std::find(styles.begin(), styles.end(), l.style) == styles.end()) styles.push_back(l.style);
    }
    std::vector<std::uint32_t> out;
    for (auto c : locomotion) {
        const auto& l = db.clips[c].labels;
        if (std::find(families.begin(), families.end(), family(l.content)) != families.end() &&
            std::find(styles.begin(), styles.end(), l.style) != styles.end())
            out.push_back(c);
    }
    return out;
}

}  // namespace s2m::cli
