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

#if defined(__unix__) && !defined(__EMSCRIPTEN__)
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#define S2M_HAVE_MMAP 1
#endif

namespace s2m::io {

inline std::string read_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw error(path.string(), std::string("cannot open: ") + std::strerror(errno));
    std::string data;
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) {
        // One read straight into the string: no intermediate buffer.
        data.resize(std::size_t(size));
        in.read(data.data(), std::streamsize(size));
        data.resize(std::size_t(in.gcount()));
    }
    // Whatever file_size did not see (a pipe, a file that grew).
    char buf[1 << 16];
    while (in.read(buf, sizeof buf) || in.gcount() > 0) data.append(buf, std::size_t(in.gcount()));
    if (in.bad()) throw error(path.string(), "read failed");
    return data;
}

/// A read-only view of a whole file. On POSIX systems the file is memory-mapped (and pre-faulted
/// with MAP_POPULATE where available), which avoids copying it and costs one page-table fill instead
/// of a fault per page; elsewhere (Emscripten, Windows) it is read into memory.
class mapped_file {
public:
    explicit mapped_file(const std::filesystem::path& path) {
#ifdef S2M_HAVE_MMAP
        const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw error(path.string(), std::string("cannot open: ") + std::strerror(errno));
        struct stat st {};
        if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
            int flags = MAP_PRIVATE;
#ifdef MAP_POPULATE
            flags |= MAP_POPULATE;
#endif
            void* p = ::mmap(nullptr, std::size_t(st.st_size), PROT_READ, flags, fd, 0);
            if (p != MAP_FAILED) {
                map_ = p;
                size_ = std::size_t(st.st_size);
            }
        }
        ::close(fd);
        if (map_) return;
#endif
        copy_ = read_file(path);  // not mappable (empty, a pipe, ...) or no mmap
    }
    ~mapped_file() {
#ifdef S2M_HAVE_MMAP
        if (map_) ::munmap(map_, size_);
#endif
    }
    mapped_file(const mapped_file&) = delete;
    mapped_file& operator=(const mapped_file&) = delete;

    std::string_view text() const noexcept {
        return map_ ? std::string_view(static_cast<const char*>(map_), size_) : std::string_view(copy_);
    }

private:
    void* map_ = nullptr;
    std::size_t size_ = 0;
    std::string copy_;
};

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

/// An output file written as a stream under a temporary name beside `path`, renamed onto `path` by
/// commit(); destroyed uncommitted (an error, an interruption), it removes the temporary file, so
/// nothing partial is ever left under the final name.
class atomic_output {
public:
    explicit atomic_output(std::filesystem::path path) : path_(std::move(path)), tmp_(temporary_path_for(path_)) {
        out_.open(tmp_, std::ios::binary | std::ios::trunc);
        if (!out_) throw error(path_.string(), std::string("cannot write: ") + std::strerror(errno));
    }
    atomic_output(const atomic_output&) = delete;
    atomic_output& operator=(const atomic_output&) = delete;
    ~atomic_output() {
        if (committed_) return;
        out_.close();
        std::error_code ignore;
        std::filesystem::remove(tmp_, ignore);
    }

    std::ostream& stream() noexcept { return out_; }
    const std::filesystem::path& path() const noexcept { return path_; }
    /// Throws if a write failed so far (disk full), naming the file.
    void check() const {
        if (!out_) throw error(path_.string(), "write failed (disk full?)");
    }
    /// Flushes, closes and renames onto the final name.
    void commit() {
        out_.flush();
        check();
        out_.close();
        std::error_code ec;
        std::filesystem::rename(tmp_, path_, ec);
        if (ec) throw error(path_.string(), "cannot write: " + ec.message());
        committed_ = true;
    }

private:
    std::filesystem::path path_, tmp_;
    std::ofstream out_;
    bool committed_ = false;
};

}  // namespace s2m::io
