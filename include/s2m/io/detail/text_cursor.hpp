// A forward cursor over an in-memory text: whitespace-separated tokens and whole lines, with the
// current line number for error messages. Accepts LF and CRLF line ends, tabs and a UTF-8 BOM.
#pragma once

#include <s2m/core/error.hpp>

#include <cstddef>
#include <string>
#include <string_view>

namespace s2m::detail {

inline bool is_space(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// A token as it may be shown in an error message: printable ASCII, at most 40 characters.
inline std::string printable(std::string_view s) {
    std::string out;
    for (char ch : s.substr(0, 40)) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c < 0x7f) {
            out += ch;
        } else {
            static constexpr char hex[] = "0123456789abcdef";
            out += "\\x";
            out += hex[c >> 4];
            out += hex[c & 15];
        }
    }
    if (s.size() > 40) out += "...";
    return out;
}

class text_cursor {
public:
    text_cursor(std::string_view text, std::string_view source) : p_(text.data()), end_(text.data() + text.size()), source_(source) {
        if (text.substr(0, 3) == "\xEF\xBB\xBF") p_ += 3;
    }

    std::size_t line() const noexcept { return line_; }
    std::string_view source() const noexcept { return source_; }
    bool at_end() const noexcept { return p_ == end_; }
    const char* position() const noexcept { return p_; }
    std::size_t remaining() const noexcept { return std::size_t(end_ - p_); }

    /// Skips spaces and line ends; false at the end of the text.
    bool skip_whitespace() noexcept {
        while (p_ != end_) {
            if (*p_ == '\n') ++line_;
            else if (!is_space(*p_)) return true;
            ++p_;
        }
        return false;
    }

    /// The next whitespace-separated token, or an empty view at the end of the text.
    std::string_view token() noexcept {
        if (!skip_whitespace()) return {};
        const char* b = p_;
        while (p_ != end_ && *p_ != '\n' && !is_space(*p_)) ++p_;
        return {b, std::size_t(p_ - b)};
    }

    /// The rest of the current line, trimmed; the cursor moves to the line end (not past it).
    std::string_view rest_of_line() noexcept {
        while (p_ != end_ && is_space(*p_)) ++p_;
        const char* b = p_;
        while (p_ != end_ && *p_ != '\n') ++p_;
        const char* e = p_;
        while (e != b && is_space(e[-1])) --e;
        return {b, std::size_t(e - b)};
    }

    /// The next line (without its line end), advancing past it; its line number is line() before
    /// the call.
    std::string_view next_line() noexcept {
        const char* b = p_;
        while (p_ != end_ && *p_ != '\n') ++p_;
        std::string_view l(b, std::size_t(p_ - b));
        if (p_ != end_) {
            ++p_;
            ++line_;
        }
        return l;
    }

    error fail(std::string what) const { return error::at_line(source_, line_, std::move(what)); }
    error fail_at(std::size_t line, std::string what) const { return error::at_line(source_, line, std::move(what)); }

private:
    const char* p_;
    const char* end_;
    std::string_view source_;
    std::size_t line_ = 1;
};

}  // namespace s2m::detail
