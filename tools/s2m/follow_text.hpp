// `s2m follow --text`: the locomotion clips an action text asks for (retrieve/locomotion.hpp), by the
// embedded lexical encoder. Falls back to every locomotion clip, with a warning, when the text fits
// none of them.
#pragma once

#include "data_files.hpp"

#include <s2m/db/motion_database.hpp>
#include <s2m/retrieve/locomotion.hpp>
#include <s2m/retrieve/text_match.hpp>
#include <s2m/text/lexical_encoder.hpp>
#include <s2m/text/lexicon.hpp>

#include <string>
#include <vector>

namespace s2m::cli {

inline locomotion_choice narrow_by_text(const motion_database& db, const std::string& text,
                                        std::vector<std::string>& warnings) {
    const lexicon lex = lexicon::load(data_file("lexicon.s2mlex"));
    const lexical_encoder enc(lex);
    const text_matcher match(enc, db);
    const locomotion_choice c = choose_locomotion(db, match.scores(text));
    if (!c.matched)
        warnings.push_back("--text '" + text + "' fits no locomotion clip (best similarity " +
                           std::to_string(c.best_similarity) + "): following with every locomotion clip");
    return c;
}

}  // namespace s2m::cli
