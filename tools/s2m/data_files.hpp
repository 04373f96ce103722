// Where the program finds its built-in data (data/: the default database, the lexicon, the default
// scene): $S2M_DATA_DIR if set, else the source tree it was built from, else the installed share
// folder beside the binary (<prefix>/share/story2motion).
#pragma once

#include <filesystem>
#include <string>

namespace s2m::cli {

/// The path of data file `name`; an s2m::error naming the places searched when it is nowhere.
std::filesystem::path data_file(const std::string& name);

}  // namespace s2m::cli
