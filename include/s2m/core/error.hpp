// s2m::error: the one exception type of the library.
//
// Every parser and loader reports bad input as `WHERE: WHAT`, where WHERE says exactly where the
// problem is: `file:line` for text files, `file: /json/pointer` for JSON, `file@offset` for binary
// files. Programs print it as `error: WHERE: WHAT` and exit with status 2 (interfaces.md).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace s2m {

class error : public std::runtime_error {
public:
    error(std::string where, std::string what)
        : std::runtime_error(where.empty() ? what : where + ": " + what),
          where_(std::move(where)), what_(std::move(what)) {}

    /// `file:line`, `file: /pointer` or `file@offset`; may be empty.
    const std::string& where() const noexcept { return where_; }
    /// The problem, without the location.
    const std::string& message() const noexcept { return what_; }

    static error at_line(std::string_view file, std::size_t line, std::string what) {
        return error(std::string(file) + ":" + std::to_string(line), std::move(what));
    }
    static error at_offset(std::string_view file, std::size_t offset, std::string what) {
        return error(std::string(file) + "@" + std::to_string(offset), std::move(what));
    }
    static error at_pointer(std::string_view file, std::string_view pointer, std::string what) {
        return error(std::string(file) + ": " + std::string(pointer.empty() ? "/" : pointer),
                     std::move(what));
    }

private:
    std::string where_;
    std::string what_;
};

}  // namespace s2m
