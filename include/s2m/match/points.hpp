// Point sets for the k-nearest-neighbour indices: a small adaptor concept and a row-major view.
//
// Generic: nothing here knows about motion. Coordinates are float; the dimension is either a template
// constant (loops unroll) or `dynamic_dim` (given at run time).
#pragma once

#include <s2m/core/error.hpp>

#include <concepts>
#include <cstddef>
#include <span>
#include <string>

namespace s2m::match {

/// The dimension template argument meaning "given at run time".
inline constexpr std::size_t dynamic_dim = 0;

/// Anything with size() points of dim() coordinates, read one coordinate at a time. Indices copy what
/// they need when they are built, so the adaptor only has to live through the build.
template <class P>
concept point_source = requires(const P& p, std::size_t i, std::size_t d) {
    { p.size() } -> std::convertible_to<std::size_t>;
    { p.dim() } -> std::convertible_to<std::size_t>;
    { p.coord(i, d) } -> std::convertible_to<float>;
};

/// A view of `size()` points stored as one contiguous row-major array (point i at data + i * dim()).
/// Does not own the data.
template <std::size_t Dim = dynamic_dim> class dense_points {
public:
    dense_points() = default;
    /// Fixed dimension: `values.size()` must be a multiple of Dim.
    explicit dense_points(std::span<const float> values)
        requires(Dim != dynamic_dim)
        : dense_points(values, Dim) {}
    /// `values.size()` must be a multiple of `dim` (and `dim` equal Dim when that is fixed).
    dense_points(std::span<const float> values, std::size_t dim) : data_(values.data()), dim_(dim) {
        if (dim == 0) throw error("match::dense_points", "dimension 0");
        if (Dim != dynamic_dim && dim != Dim)
            throw error("match::dense_points",
                        "dimension " + std::to_string(dim) + " for a " + std::to_string(Dim) + "-d set");
        if (values.size() % dim != 0)
            throw error("match::dense_points", std::to_string(values.size()) +
                                                   " values is not a whole number of " +
                                                   std::to_string(dim) + "-d points");
        size_ = values.size() / dim;
    }

    std::size_t size() const noexcept { return size_; }
    std::size_t dim() const noexcept { return Dim == dynamic_dim ? dim_ : Dim; }
    const float* data() const noexcept { return data_; }
    const float* row(std::size_t i) const noexcept { return data_ + i * dim(); }
    float coord(std::size_t i, std::size_t d) const noexcept { return data_[i * dim() + d]; }

private:
    const float* data_ = nullptr;
    std::size_t size_ = 0;
    std::size_t dim_ = Dim;
};

static_assert(point_source<dense_points<>>);

}  // namespace s2m::match
