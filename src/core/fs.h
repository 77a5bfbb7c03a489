#pragma once
// Atomic file output: write to a temporary file beside the target, flush, then rename, so a
// reader (or an interrupted run) never sees a half-written table, record or cache entry.
#include <filesystem>
#include <string>
#include <string_view>

namespace pr {

void write_file_atomic(const std::filesystem::path& path, std::string_view contents);
std::string read_file(const std::filesystem::path& path);  // throws InvalidInputError naming the file

}  // namespace pr
