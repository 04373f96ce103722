// Feature normalisation: z-score per dimension, then a weight per group, so that features of very
// different magnitudes (positions in meters, velocities in m/s, unit directions) count as the
// layout's weights say. normalized = (raw - mean) / std * weight. A dimension that (nearly) never
// changes (std under min_std: 1 mm or 1 mm/s) carries nothing to match on; it keeps std = 1 so that
// noise in it (quantisation, say) is not blown up.
//
// Holden et al.'s Motion Matching scales a whole group by its mean std instead (keeping the
// group's internal proportions); `scaling::per_group` does that.
#pragma once

#include <s2m/features/layout.hpp>

#include <cmath>
#include <span>
#include <vector>

namespace s2m {

struct feature_normalizer {
    enum class scaling : std::uint8_t { per_dimension = 0, per_group = 1 };

    static constexpr double min_std = 1e-3;

    std::vector<float> mean;
    std::vector<float> scale;  // weight / std

    /// Fits to `rows` (row-major, layout.dimension() floats per row).
    void fit(std::span<const float> rows, const feature_layout& layout, scaling mode = scaling::per_dimension) {
        const std::size_t d = layout.dimension();
        const std::size_t n = d ? rows.size() / d : 0;
        std::vector<double> sum(d, 0.0), sq(d, 0.0);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t k = 0; k < d; ++k) {
                const double v = rows[i * d + k];
                sum[k] += v;
                sq[k] += v * v;
            }
        mean.assign(d, 0.0f);
        scale.assign(d, 1.0f);
        std::vector<double> sd(d, 1.0);
        for (std::size_t k = 0; k < d; ++k) {
            const double m = n ? sum[k] / double(n) : 0.0;
            const double var = n ? std::max(0.0, sq[k] / double(n) - m * m) : 0.0;
            mean[k] = float(m);
            sd[k] = std::sqrt(var);
        }
        for (std::size_t g = 0, o = 0; g < layout.groups.size(); ++g) {
            const std::size_t gd = layout.groups[g].dimension();
            double group_sd = 0;
            for (std::size_t k = o; k < o + gd; ++k) group_sd += sd[k];
            group_sd = gd ? group_sd / double(gd) : 1.0;
            for (std::size_t k = o; k < o + gd; ++k) {
                double s = mode == scaling::per_group ? group_sd : sd[k];
                if (!(s > min_std)) s = 1.0;
                scale[k] = float(double(layout.groups[g].weight) / s);
            }
            o += gd;
        }
    }

    std::size_t dimension() const noexcept { return mean.size(); }

    void apply(std::span<const float> raw, std::span<float> out) const noexcept {
        for (std::size_t k = 0; k < mean.size(); ++k) out[k] = (raw[k] - mean[k]) * scale[k];
    }
    void apply_in_place(std::span<float> row) const noexcept { apply(row, row); }
};

}  // namespace s2m
