// Fuzz target: the literate YAML config reader. Parses the input and reads every node the way the
// experiment modules do (typed reads, key lookups, canonical JSON for the cache key).
#include <exception>
#include <functional>

#include "fuzz_input.h"
#include "repro/config.h"

namespace {
void visit(const pr::ConfigNode& node, int depth) {
  if (depth > 64) return;
  auto attempt = [](auto&& read) {
    try {
      read();
    } catch (const std::exception&) {
    }
  };
  if (node.is_scalar()) {
    attempt([&] { (void)node.as_string(); });
    attempt([&] { (void)node.as_double(); });
    attempt([&] { (void)node.as_int(); });
    attempt([&] { (void)node.as_bool(); });
  } else if (node.is_sequence()) {
    attempt([&] { (void)node.as_doubles(); });
    attempt([&] { (void)node.as_strings(); });
    for (std::size_t i = 0; i < node.size(); ++i) visit(node.at(i), depth + 1);
  } else if (node.is_map()) {
    for (const std::string& key : node.keys()) visit(node[key], depth + 1);
    attempt([&] { (void)node.get_choice("mode", {"a", "b"}, "a"); });
    attempt([&] { node.reject_unknown(); });
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pr::ConfigNode root =
        pr::ConfigNode::parse(std::string(pr::fuzz::as_view(data, size)), "fuzz.yaml");
    (void)root.to_json().dump();
    visit(root, 0);
  } catch (const std::exception& error) {
    pr::fuzz::note_rejection(error);
  }
  return 0;
}
