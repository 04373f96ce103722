// Principal axes of a weighted point set, for indices that search in a rotated frame.
//
// A rotation preserves L2 distances, so searching rotated points is exact up to float rounding of the
// rotated coordinates; with the largest-variance axes first, box bounds and partial distances grow
// fastest in the first dimensions and prune early. The weights are folded in (axis a of a point x is
// sum_d T[a][d] (x_d - mean_d) with T = basis^T diag(sqrt(w))), and everything is computed in double.
#pragma once

#include <s2m/match/points.hpp>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <span>
#include <vector>

namespace s2m::match::detail {

struct principal_frame {
    std::size_t dim = 0;
    bool rotated = false;
    std::vector<double> mean;        // per input dimension (rotated only)
    std::vector<double> transform;   // dim x dim, row a = output axis a (rotated only)
    std::vector<std::size_t> order;  // not rotated: output axis a is input dimension order[a]...
    std::vector<double> scale;       // ...times scale[a] = sqrt(w)
    std::vector<double> variance;    // per output axis, decreasing

    /// Transforms one point (`dim` floats) into `out` (`dim` floats). Points and queries go through
    /// this same function, so equal inputs give bitwise equal outputs. Four partial sums in a fixed
    /// order: without them the compiler may not vectorise a double reduction.
    void apply(const float* x, float* out) const noexcept {
        if (!rotated) {   // one rounding of sqrt(w) x
            for (std::size_t a = 0; a < dim; ++a) out[a] = static_cast<float>(scale[a] * x[order[a]]);
            return;
        }
        for (std::size_t a = 0; a < dim; ++a) {
            const double* t = transform.data() + a * dim;
            double s[4] = {0.0, 0.0, 0.0, 0.0};
            std::size_t d = 0;
            for (; d + 4 <= dim; d += 4)
                for (std::size_t l = 0; l < 4; ++l)
                    s[l] += t[d + l] * (static_cast<double>(x[d + l]) - mean[d + l]);
            for (; d < dim; ++d) s[0] += t[d] * (static_cast<double>(x[d]) - mean[d]);
            out[a] = static_cast<float>((s[0] + s[2]) + (s[1] + s[3]));
        }
    }
};

/// The principal frame of `points` under per-dimension weights `w`. With `rotate` false, the frame
/// only scales by sqrt(w) and orders the dimensions by decreasing weighted variance: no mixing and no
/// centring, so each output is one rounding of sqrt(w_d) x_d (and the eigen-decomposition is skipped).
template <point_source Points>
principal_frame principal_axes(const Points& points, std::span<const float> w, bool rotate) {
    const std::size_t n = points.size(), dim = points.dim();
    const auto D = static_cast<Eigen::Index>(dim);
    principal_frame f;
    f.dim = dim;
    std::vector<double> sw(dim);
    for (std::size_t d = 0; d < dim; ++d) sw[d] = std::sqrt(static_cast<double>(w[d]));

    Eigen::VectorXd mean = Eigen::VectorXd::Zero(D);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t d = 0; d < dim; ++d) mean[static_cast<Eigen::Index>(d)] += static_cast<double>(points.coord(i, d));
    if (n) mean /= static_cast<double>(n);
    Eigen::MatrixXd basis = Eigen::MatrixXd::Identity(D, D);   // columns: output axes
    Eigen::VectorXd variance = Eigen::VectorXd::Zero(D);
    auto centred = [&](std::size_t i, std::size_t d) {
        return sw[d] * (static_cast<double>(points.coord(i, d)) - mean[static_cast<Eigen::Index>(d)]);
    };
    if (!rotate) {   // only the per-dimension variances
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t d = 0; d < dim; ++d) variance[static_cast<Eigen::Index>(d)] += centred(i, d) * centred(i, d);
        if (n) variance /= static_cast<double>(n);
    } else {
        // The weighted, centred scatter, in blocks of rows so that it runs as a matrix product.
        Eigen::MatrixXd scatter = Eigen::MatrixXd::Zero(D, D);
        constexpr std::size_t block = 512;
        Eigen::MatrixXd rows(D, static_cast<Eigen::Index>(block));
        for (std::size_t b = 0; b < n; b += block) {
            const std::size_t m = std::min(block, n - b);
            for (std::size_t j = 0; j < m; ++j)
                for (std::size_t d = 0; d < dim; ++d)
                    rows(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(j)) = centred(b + j, d);
            scatter.selfadjointView<Eigen::Lower>().rankUpdate(rows.leftCols(static_cast<Eigen::Index>(m)));
        }
        scatter = scatter.selfadjointView<Eigen::Lower>();
        if (n) scatter /= static_cast<double>(n);
        variance = scatter.diagonal();
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scatter);
        if (eig.info() == Eigen::Success) {
            basis = eig.eigenvectors();
            variance = eig.eigenvalues();
        }   // else keep the identity: still exact, only slower
        f.mean.assign(mean.data(), mean.data() + D);
    }
    // Largest variance first (Eigen sorts eigenvalues increasingly; the diagonal is unsorted).
    std::vector<std::size_t> order(dim);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return variance[static_cast<Eigen::Index>(a)] > variance[static_cast<Eigen::Index>(b)];
    });
    f.rotated = rotate;
    f.variance.resize(dim);
    for (std::size_t a = 0; a < dim; ++a) f.variance[a] = std::max(0.0, variance[static_cast<Eigen::Index>(order[a])]);
    if (!rotate) {
        f.order = order;
        f.scale.resize(dim);
        for (std::size_t a = 0; a < dim; ++a) f.scale[a] = sw[order[a]];
        return f;
    }
    f.transform.assign(dim * dim, 0.0);
    for (std::size_t a = 0; a < dim; ++a) {
        const auto col = static_cast<Eigen::Index>(order[a]);
        for (std::size_t d = 0; d < dim; ++d)
            f.transform[a * dim + d] = basis(static_cast<Eigen::Index>(d), col) * sw[d];
    }
    return f;
}

}  // namespace s2m::match::detail
