// Candidates for motion matching (the paper's section 3.2, first step): the top-K1 clips by text
// similarity, then outlier removal, "to reject noisy motion clips that are far from the distribution
// center" of the candidates.
//
//   auto c = s2m::select_candidates(db, matcher.top_k(text, options.k1), options);
//   if (!c.matched) report c.warning, stand or skip;  else motion_matcher::set_candidates(c.clips)
//
// Outliers: each candidate clip is summarised by the mean of its normalised pose features (the
// lower- and upper-body groups: what the body does, not where it goes). The centre is the
// per-dimension median of those means (robust to the outliers themselves); a clip whose distance to
// it exceeds median + `outlier_mads` * 1.4826 * MAD of the distances (a robust z-score above 3 by
// default) is removed. With fewer than `min_for_outliers` candidates nothing is removed.
// A text whose best similarity is under `min_similarity` has no acceptable clip: `matched` is false;
// clips under `relative_similarity` times the best are not candidates.
#pragma once

#include <s2m/db/motion_database.hpp>
#include <s2m/retrieve/text_match.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace s2m {

struct candidate_options {
    std::size_t k1 = 16;              ///< clips kept by text similarity
    float min_similarity = 0.15f;     ///< below this the text matched nothing
    double outlier_mads = 3.0;        ///< robust z-score above which a clip is an outlier
    std::size_t min_for_outliers = 5; ///< fewer candidates: keep them all
    /// A clip is a candidate only if its similarity is at least this share of the best one (and at
    /// least min_similarity): the top-K1 of a content the database has few clips of would otherwise
    /// be filled with unrelated clips, and matching would pick them for their pose (measured on the
    /// default story: a third of "dance" frames were walks before this cut).
    float relative_similarity = 0.5f;
};

struct candidate_set {
    std::vector<std::uint32_t> clips;     ///< what motion matching searches, best text match first
    std::vector<float> similarity;        ///< per kept clip
    std::vector<std::uint32_t> outliers;  ///< removed clips
    bool matched = true;
    std::string warning;                  ///< why not matched
};

inline candidate_set select_candidates(const motion_database& db, const std::vector<clip_similarity>& ranked,
                                       const candidate_options& o = {}) {
    candidate_set out;
    if (ranked.empty() || ranked.front().similarity < o.min_similarity) {
        char b[96];
        std::snprintf(b, sizeof b, "best text similarity %.3f is under %.2f", ranked.empty() ? 0.0 : double(ranked.front().similarity),
                      double(o.min_similarity));
        out.matched = false;
        out.warning = b;
        return out;
    }
    const float cut = std::max(o.min_similarity, o.relative_similarity * ranked.front().similarity);
    std::size_t n = std::min(ranked.size(), o.k1);
    while (n > 1 && ranked[n - 1].similarity < cut) --n;   // ranked is best first
    // Pose groups' values in a feature row.
    std::vector<std::size_t> dims;
    for (std::size_t g = 0; g < db.layout.groups.size(); ++g)
        if (db.layout.groups[g].name != "trajectory")
            for (std::size_t k = 0; k < db.layout.groups[g].dimension(); ++k) dims.push_back(db.layout.offset(g) + k);
    std::vector<double> means(n * dims.size(), 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& c = db.clips[ranked[i].clip];
        for (std::uint32_t f = c.first_frame; f < c.end_frame(); ++f) {
            const auto row = db.normalized_row(f);
            for (std::size_t k = 0; k < dims.size(); ++k) means[i * dims.size() + k] += row[dims[k]];
        }
        for (std::size_t k = 0; k < dims.size(); ++k) means[i * dims.size() + k] /= std::max<std::uint32_t>(c.frame_count, 1);
    }
    auto median = [](std::vector<double> v) {
        if (v.empty()) return 0.0;
        const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
        std::nth_element(v.begin(), mid, v.end());
        const double hi = *mid;
        if (v.size() % 2) return hi;
        return 0.5 * (hi + *std::max_element(v.begin(), mid));
    };
    std::vector<double> dist(n, 0.0);
    if (n >= o.min_for_outliers && !dims.empty()) {
        std::vector<double> centre(dims.size()), column(n);
        for (std::size_t k = 0; k < dims.size(); ++k) {
            for (std::size_t i = 0; i < n; ++i) column[i] = means[i * dims.size() + k];
            centre[k] = median(column);
        }
        for (std::size_t i = 0; i < n; ++i) {
            double s = 0;
            for (std::size_t k = 0; k < dims.size(); ++k) s += (means[i * dims.size() + k] - centre[k]) * (means[i * dims.size() + k] - centre[k]);
            dist[i] = std::sqrt(s);
        }
        const double md = median(dist);
        std::vector<double> dev(n);
        for (std::size_t i = 0; i < n; ++i) dev[i] = std::abs(dist[i] - md);
        const double limit = md + o.outlier_mads * 1.4826 * median(dev);
        for (std::size_t i = 0; i < n; ++i)
            if (dist[i] > limit && dist[i] > md) out.outliers.push_back(std::uint32_t(ranked[i].clip));
    }
    for (std::size_t i = 0; i < n; ++i) {
        const auto c = std::uint32_t(ranked[i].clip);
        if (std::find(out.outliers.begin(), out.outliers.end(), c) != out.outliers.end()) continue;
        out.clips.push_back(c);
        out.similarity.push_back(ranked[i].similarity);
    }
    return out;
}

}  // namespace s2m
