#include "data_files.hpp"

#include <s2m/core/error.hpp>

#include <cstdlib>
#include <system_error>
#include <vector>

namespace s2m::cli {

namespace {
std::filesystem::path executable_dir() {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return ec ? std::filesystem::path() : self.parent_path();
}
}  // namespace

std::filesystem::path data_file(const std::string& name) {
    std::vector<std::filesystem::path> dirs;
    if (const char* env = std::getenv("S2M_DATA_DIR"); env && *env) dirs.emplace_back(env);
    dirs.emplace_back(S2M_SOURCE_DATA_DIR);
    if (const auto exe = executable_dir(); !exe.empty()) dirs.push_back(exe.parent_path() / "share" / "story2motion");
    std::string searched;
    for (const auto& d : dirs) {
        std::error_code ec;
        if (std::filesystem::is_regular_file(d / name, ec)) return d / name;
        searched += (searched.empty() ? "" : ", ") + d.string();
    }
    throw s2m::error(name, "built-in data file not found (searched " + searched + "; set S2M_DATA_DIR)");
}

}  // namespace s2m::cli
