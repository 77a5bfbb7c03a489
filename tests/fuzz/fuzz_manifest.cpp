// Fuzz target: a dataset manifest.yaml (the file `data prepare` writes and every table reads).
#include <exception>

#include "data/manifest.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pr::fuzz::write_input("manifest.yaml", pr::fuzz::as_view(data, size));
  try {
    (void)pr::read_manifest(path);
  } catch (const std::exception& error) {
    pr::fuzz::note_rejection(error);
  }
  return 0;
}
