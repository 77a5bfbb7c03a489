// Fuzz target: a .vts ground-truth file against a raw mesh of 1000 vertices.
#include <exception>

#include "data/raw_readers.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr int kRawVertices = 1000;
  const auto path = pr::fuzz::write_input("shape.vts", pr::fuzz::as_view(data, size));
  try {
    for (const int index : pr::read_vts(path, kRawVertices, "shape.off"))
      if (index < 0 || index >= kRawVertices) __builtin_trap();  // accepted indices are in range
  } catch (const std::exception& error) {
    pr::fuzz::note_rejection(error);
  }
  return 0;
}
