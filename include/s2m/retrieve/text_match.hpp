// s2m::text_matcher: the text half of text-based motion retrieval (the paper's section 3.2): how well
// every clip of a motion database fits an action text, and the top-K1 clips that motion matching
// then chooses among. Works with any s2m::text_encoder (text/text_encoder.hpp).
//
//   const s2m::lexical_encoder enc(lex);
//   const s2m::text_matcher match(enc, db);                 // encodes the clips' texts once
//   auto best = match.top_k("a tired old man walks", 20);   // [{clip, similarity}], best first
//
// A clip's content and style are described and encoded separately (a Bandai label by its meaning,
// db/bandai_labels.hpp: "walk backwards", "tired, exhausted"; any other clip by its labels' content,
// or else text, and style), each distinct description once, so that the content decides and style
// words steer among the clips of a content:
//
//   similarity(clip) = c + max(c, 0) * (style_weight * s + normal_preference * [style is "normal"])
//   c = cos(action, content text),  s = cos(action, style text), counted as 0 below style_threshold
//
// The style terms are scaled by the content cosine (`style_scaled_by_content`; false gives the
// plain sum c + style_weight * s + ...): with the plain sum a style lifts clips whose content does
// not fit ("danced happily" found a happy walk backwards above the database's one short dance, which
// is in the normal style only). A style cosine under style_threshold (0.1; an unrelated style mostly
// stays under 0.06) means the action does not name that style; the normal preference (0.03, less than
// style_weight * style_threshold, so any named style outweighs it) makes a plain "walk" a normal
// walk.
//
// Ties go to the lower clip index, so results are deterministic.
#pragma once

#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/text/text_encoder.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

struct text_match_options {
    float style_weight = 1.0f;         ///< of the style text's cosine
    float normal_preference = 0.03f;   ///< for "normal" clips (a named style outweighs it)
    float style_threshold = 0.1f;      ///< style cosines below this count as 0 (the style is not named)
    /// Scale the style terms by the content cosine (the default), so that a style cannot lift a clip
    /// whose content does not fit; false: plain sums.
    bool style_scaled_by_content = true;
};

/// One clip and how well it fits an action text.
struct clip_similarity {
    std::size_t clip = 0;
    float similarity = 0;
};

/// The k best of per-clip scores, best first; ties to the lower clip index.
inline std::vector<clip_similarity> top_k(std::span<const float> scores, std::size_t k) {
    std::vector<clip_similarity> all(scores.size());
    for (std::size_t c = 0; c < scores.size(); ++c) all[c] = {c, scores[c]};
    const auto better = [](const clip_similarity& a, const clip_similarity& b) {
        return a.similarity > b.similarity || (a.similarity == b.similarity && a.clip < b.clip);
    };
    k = std::min(k, all.size());
    std::partial_sort(all.begin(), all.begin() + std::ptrdiff_t(k), all.end(), better);
    all.resize(k);
    return all;
}

/// What a clip's content is, in words: a Bandai content's meaning, else the content label, else
/// the clip's text.
inline std::string clip_content_text(const clip_labels& l) {
    if (const auto m = bandai::meaning(l.content, true)) return std::string(*m);
    return l.content.empty() ? l.text : l.content;
}
/// What a clip's style is, in words: a Bandai style's meaning, else the style label.
inline std::string clip_style_text(const clip_labels& l) {
    if (const auto m = bandai::meaning(l.style, false)) return std::string(*m);
    return l.style;
}

template <text_encoder E>
class text_matcher {
public:
    /// Encodes the database's distinct content and style texts. Keeps &encoder (it must outlive
    /// the matcher), not the database.
    text_matcher(const E& encoder, const motion_database& db, text_match_options options = {})
        : encoder_(&encoder), options_(options), dim_(static_cast<std::size_t>(encoder.dimension())) {
        clips_.reserve(db.clips.size());
        for (const db_clip& c : db.clips) {
            clip_entry e;
            e.content = intern(clip_content_text(c.labels), contents_);
            e.style = intern(clip_style_text(c.labels), styles_);
            e.normal = c.labels.style == "normal";
            clips_.push_back(e);
        }
        auto encode_all = [&](texts& t) {
            t.vectors.assign(t.text.size() * dim_, 0.0f);
            t.norms.assign(t.text.size(), 0.0);
            for (std::size_t i = 0; i < t.text.size(); ++i) {
                const std::span<float> v = std::span<float>(t.vectors).subspan(i * dim_, dim_);
                encoder_->encode(t.text[i], v);
                double n = 0;
                for (const float x : v) n += double(x) * double(x);
                t.norms[i] = std::sqrt(n);
            }
        };
        encode_all(contents_);
        encode_all(styles_);
    }

    std::size_t clip_count() const noexcept { return clips_.size(); }
    const text_match_options& options() const noexcept { return options_; }
    /// The texts a clip was encoded from.
    std::string_view content_text(std::size_t c) const { return contents_.text[clips_[c].content]; }
    std::string_view style_text(std::size_t c) const { return styles_.text[clips_[c].style]; }

    /// similarity(clip) for every clip into `out` (size clip_count()).
    void scores(std::string_view action, std::span<float> out) const {
        std::vector<float> v(dim_, 0.0f);
        encoder_->encode(action, std::span<float>(v));
        scores_of_embedding(v, out);
    }
    std::vector<float> scores(std::string_view action) const {
        std::vector<float> out(clips_.size(), 0.0f);
        scores(action, out);
        return out;
    }
    /// The same for an action already encoded (dimension() floats).
    void scores_of_embedding(std::span<const float> action, std::span<float> out) const {
        // Cosines over the action's nonzero entries (a lexical vector has a few hundred; a dense
        // one has all), with the texts' norms computed once.
        std::vector<std::uint32_t> nonzero;
        double action_norm = 0;
        for (std::size_t i = 0; i < action.size() && i < dim_; ++i)
            if (action[i] != 0.0f) {
                nonzero.push_back(std::uint32_t(i));
                action_norm += double(action[i]) * double(action[i]);
            }
        action_norm = std::sqrt(action_norm);
        auto cos = [&](const texts& t, std::size_t i) {
            if (action_norm <= 0 || t.norms[i] <= 0) return 0.0f;
            const std::span<const float> v = t.vector(i, dim_);
            double dot = 0;
            for (const std::uint32_t k : nonzero) dot += double(action[k]) * double(v[k]);
            return float(dot / (action_norm * t.norms[i]));
        };
        std::vector<float> content(contents_.text.size()), style(styles_.text.size());
        for (std::size_t i = 0; i < content.size(); ++i) content[i] = cos(contents_, i);
        for (std::size_t i = 0; i < style.size(); ++i) {
            const float s = cos(styles_, i);
            style[i] = s >= options_.style_threshold ? s : 0.0f;  // below it, the action names no such style
        }
        for (std::size_t c = 0; c < clips_.size() && c < out.size(); ++c) {
            const clip_entry& e = clips_[c];
            const float cc = content[e.content];
            const float steer = options_.style_weight * style[e.style] + (e.normal ? options_.normal_preference : 0.0f);
            out[c] = cc + (options_.style_scaled_by_content ? std::max(cc, 0.0f) : 1.0f) * steer;
        }
    }

    /// The k clips that fit the action best (the paper's top-K1), best first; ties to the lower
    /// clip index.
    std::vector<clip_similarity> top_k(std::string_view action, std::size_t k) const {
        const std::vector<float> s = scores(action);
        return s2m::top_k(s, k);
    }

private:
    struct texts {
        std::vector<std::string> text;
        std::vector<float> vectors;
        std::vector<double> norms;
        std::span<const float> vector(std::size_t i, std::size_t dim) const {
            return std::span<const float>(vectors).subspan(i * dim, dim);
        }
    };
    struct clip_entry {
        std::size_t content = 0, style = 0;
        bool normal = false;
    };
    static std::size_t intern(std::string s, texts& t) {
        for (std::size_t i = 0; i < t.text.size(); ++i)
            if (t.text[i] == s) return i;
        t.text.push_back(std::move(s));
        return t.text.size() - 1;
    }

    const E* encoder_;
    text_match_options options_;
    std::size_t dim_;
    texts contents_, styles_;
    std::vector<clip_entry> clips_;
};

}  // namespace s2m
