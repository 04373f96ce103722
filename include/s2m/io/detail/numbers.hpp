// Locale-independent, allocation-free number parsing and formatting for the text formats.
// Parsing uses fast_float (libfast-float-dev), which also builds with Emscripten's libc++ where
// std::from_chars has no floating-point overload. Formatting uses std::to_chars where the standard
// library has it and snprintf (with the "C" locale semantics of %g) elsewhere.
#pragma once

#include <fast_float/fast_float.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <system_error>

namespace s2m::detail {

/// Parses one decimal floating-point number at [first, last): "1", "-2.5", ".0083333", "1e-07",
/// "+3". Returns the end of the number, or nullptr if there is none or it is not finite.
inline const char* parse_double(const char* first, const char* last, double& value) noexcept {
    if (first != last && *first == '+') ++first;  // from_chars grammar has no leading '+'
    const auto r = fast_float::from_chars(first, last, value);
    if (r.ec != std::errc() || !std::isfinite(value)) return nullptr;
    return r.ptr;
}

/// Parses a whole token as a number; false if anything is left over.
inline bool parse_double(std::string_view token, double& value) noexcept {
    const char* end = parse_double(token.data(), token.data() + token.size(), value);
    return end == token.data() + token.size();
}

inline bool parse_integer(std::string_view token, long long& value) noexcept {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    const auto r = std::from_chars(first, last, value);
    return r.ec == std::errc() && r.ptr == last;
}

/// Appends `v` with `precision` significant digits in the shortest of fixed or exponent form;
/// never writes "-0".
inline void append_double(std::string& out, double v, int precision = 9) {
    if (v == 0.0) v = 0.0;  // -0 -> 0
    char buf[40];
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
    out.append(buf, r.ptr);
#else
    const int n = std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    out.append(buf, std::size_t(n));
#endif
}

}  // namespace s2m::detail
