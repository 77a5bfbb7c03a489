#pragma once
// Shared by the fuzz harnesses: the readers under test take paths, so each input is written to a
// file in a per-process scratch folder first. Expected rejections are exceptions derived from
// std::exception; anything else (a crash, an ASan report, a hang, a huge allocation) is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace pr::fuzz {

inline std::filesystem::path scratch_file(const std::string& name) {
  static const std::filesystem::path dir = [] {
    const auto made = std::filesystem::temp_directory_path() / ("pr-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(made);
    return made;
  }();
  return dir / name;
}

inline std::filesystem::path write_input(const std::string& name, std::string_view bytes) {
  const std::filesystem::path path = scratch_file(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

inline std::string_view as_view(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// With PR_FUZZ_VERBOSE set (the replay test sets it), say why an input was rejected, so a seed
// that no longer parses is visible instead of silently fuzzing only the error paths.
inline void note_rejection(const std::exception& error) {
  static const bool verbose = std::getenv("PR_FUZZ_VERBOSE") != nullptr;
  if (verbose) std::fprintf(stderr, "  rejected: %s\n", error.what());
}

}  // namespace pr::fuzz
