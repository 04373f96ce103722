// Helpers shared by the sub-commands: numbers of options, and text from a file or standard input.
#include "commands.hpp"

#include <s2m/io/file.hpp>

#include <charconv>
#include <cmath>
#include <iostream>
#include <iterator>

namespace s2m::cli {

double round4(double v) { return std::round(v * 1e4) / 1e4; }

bool parse_number(std::string_view s, double& v) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string_view::npos) return false;
    s = s.substr(b, s.find_last_not_of(" \t") - b + 1);
    const char* first = s.data();
    if (s[0] == '+') ++first;
    const auto [end, ec] = std::from_chars(first, s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && std::isfinite(v);
}

std::string read_input(const std::string& path) {
    if (path != "-") return io::read_file(path);
    return {std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>()};
}

}  // namespace s2m::cli
