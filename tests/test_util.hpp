// Helpers shared by the test suites: fixture paths and the real-data locations.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace s2m::test {

inline std::filesystem::path fixture(const std::string& relative) {
    return std::filesystem::path(S2M_FIXTURES_DIR) / relative;
}
inline std::filesystem::path shared_dir() { return S2M_SHARED_DIR; }
/// A committed file of the repository's data/ folder (the default database, the lexicon, ...).
inline std::filesystem::path repo_data(const std::string& name) {
    return std::filesystem::path(S2M_FIXTURES_DIR).parent_path().parent_path() / "data" / name;
}

/// The unpacked takes of Bandai archive dsN (by the unpack_dsN ctest fixture), or empty when not
/// available.
inline std::filesystem::path bandai_data_dir(int n) {
    const auto d = std::filesystem::path(S2M_UNPACK_DIR) / ("ds" + std::to_string(n)) / "dataset" /
                   ("Bandai-Namco-Research-Motiondataset-" + std::to_string(n)) / "data";
    std::error_code ec;
    return std::filesystem::is_directory(d, ec) ? d : std::filesystem::path();
}
inline std::filesystem::path ds1_data_dir() { return bandai_data_dir(1); }

inline std::vector<std::filesystem::path> files_with_extension(const std::filesystem::path& dir,
                                                               const std::string& ext) {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    if (dir.empty() || !std::filesystem::is_directory(dir, ec)) return out;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        if (e.path().extension() == ext) out.push_back(e.path());
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace s2m::test
