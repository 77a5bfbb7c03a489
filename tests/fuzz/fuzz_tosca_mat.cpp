// Fuzz target: TOSCA's MATLAB release through matio (a struct with X, Y, Z, TRIV).
#include <exception>

#include "data/raw_readers.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pr::fuzz::write_input("shape.mat", pr::fuzz::as_view(data, size));
  try {
    (void)pr::read_tosca_mat(path);
  } catch (const std::exception& error) {
    pr::fuzz::note_rejection(error);
  }
  return 0;
}
