// Fuzz target: TOSCA's ASCII release. The input is split at its first NUL byte into the .vert and
// the .tri file (no NUL: all of it is both).
#include <exception>

#include "data/raw_readers.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = pr::fuzz::as_view(data, size);
  const std::size_t split = bytes.find('\0');
  const std::string_view vert = split == std::string_view::npos ? bytes : bytes.substr(0, split);
  const std::string_view tri = split == std::string_view::npos ? bytes : bytes.substr(split + 1);
  const auto vert_path = pr::fuzz::write_input("shape.vert", vert);
  const auto tri_path = pr::fuzz::write_input("shape.tri", tri);
  try {
    const pr::TriMesh mesh = pr::read_tosca_ascii(vert_path, tri_path);
    if (mesh.V.rows() == 0 || mesh.F.rows() == 0) __builtin_trap();  // empty files must be errors
  } catch (const std::exception& error) {
    pr::fuzz::note_rejection(error);
  }
  return 0;
}
