// Whole-file reading and atomic writing. Outputs are written under a temporary name beside the
// target and renamed when complete, so a failed or interrupted run never leaves a partial file
// under the final name (interfaces.md).
#pragma once

#include <s2m/core/error.hpp>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>

namespace s2m::io {

inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw error(path.string(), std::string("cannot open: ") + std::strerror(errno));
    std::string data;
    char buf[1 << 16];
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) data.reserve(std::size_t(size));
    while (in.read(buf, sizeof buf) || in.gcount() > 0) data.append(buf, std::size_t(in.gcount()));
    if (in.bad()) throw error(path.string(), "read failed");
    return data;
}

/// A temporary path beside `target`, unique within this process.
inline std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
    static std::atomic<unsigned> counter{0};
    std::filesystem::path tmp = target;
    tmp += ".partial-" + std::to_string(counter++);
    return tmp;
}

/// Writes `data` to `path` atomically (temporary file + rename).
inline void write_file_atomic(const std::filesystem::path& path, std::string_view data) {
    const std::filesystem::path tmp = temporary_path_for(path);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw error(path.string(), std::string("cannot write: ") + std::strerror(errno));
        out.write(data.data(), std::streamsize(data.size()));
        out.flush();
        if (!out) {
            std::error_code ignore;
            std::filesystem::remove(tmp, ignore);
            throw error(path.string(), "write failed (disk full?)");
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignore;
        std::filesystem::remove(tmp, ignore);
        throw error(path.string(), "cannot write: " + ec.message());
    }
}

}  // namespace s2m::io
