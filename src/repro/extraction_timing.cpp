#include "repro/extraction_timing.h"

#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/parallel.h"
#include "repro/cache.h"
#include "repro/descriptor_store.h"
#include "repro/geometry_cache.h"
#include "repro/shard_policy.h"
#include "repro/stages.h"

namespace pr {
namespace {

constexpr int kExtractionTimingStageVersion = 1;

std::string host_name() {
  std::array<char, 256> host{};
  return ::gethostname(host.data(), host.size() - 1) == 0 ? std::string(host.data()) : "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> text{};
  std::strftime(text.data(), text.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text.data();
}

}  // namespace

ExtractionTimer::ExtractionTimer(Cache& cache, GeometryCache& geometry, DescriptorStore& descriptors,
                                 const ShardPolicy& shards, bool retime)
    : cache_(cache), geometry_(geometry), descriptors_(descriptors), shards_(shards), retime_(retime) {}

double ExtractionTimer::time_extraction(const Manifest& dataset, std::size_t index,
                                        const DescriptorSpec& spec) {
  if (!shards_.owns(index)) return 0.0;  // a shard times (and so extracts) only its own shapes
  TriMesh mesh = geometry_.geometry(dataset, index).mesh;
  // Timed from the loaded mesh: operator assembly, spectrum (spectral families) and descriptor.
  const auto start = std::chrono::steady_clock::now();
  const ShapeGeometry g = make_geometry(std::move(mesh));
  Spectrum spectrum;
  if (spec.needs_spectrum()) spectrum = compute_shape_spectrum(g, spec.spectrum(), spec.mass);
  nlohmann::json details;
  const Mat descriptor =
      compute_raw_descriptor(g, spec.needs_spectrum() ? &spectrum : nullptr, spec, &details);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (descriptor.rows() != g.mesh.num_vertices())
    throw std::logic_error("descriptor has the wrong row count");
  // The timed computation is the same one the cache would run, so keep its result: a table that
  // both times and evaluates a method then extracts each timed shape once.
  const std::string key = raw_descriptor_key(g, spec);
  const std::string stage = descriptor_stage(spec.family());
  if (!cache_.load_matrix(stage, key)) {
    if (!details.is_null())
      cache_.store_blob(stages::kDgmDetails, key, details.dump());  // details before the descriptor
    cache_.store_matrix(stage, key, descriptor);
  }
  return seconds;
}

ExtractionTiming ExtractionTimer::extraction_timing(const Manifest& dataset, std::size_t index,
                                                    const DescriptorSpec& spec) {
  const std::string stage = stages::kExtractionTiming;
  // What time_extraction measures is fixed by the descriptor it computes: the descriptor key
  // (mesh hash + canonical spec + descriptor version) identifies the measurement.
  const std::string key = cache_key(stage, kExtractionTimingStageVersion,
                                    {{"measures", "operators + spectrum (spectral families) + descriptor"}},
                                    {descriptors_.descriptor_key(dataset, index, spec)});
  const auto parse = [](const nlohmann::json& j, bool reused) {
    ExtractionTiming timing;
    timing.seconds = j.at("seconds").get<double>();
    timing.host = j.at("host").get<std::string>();
    timing.measured_utc = j.at("measured_utc").get<std::string>();
    timing.threads = j.at("threads").get<int>();
    timing.reused = reused;
    return timing;
  };
  bool measured = false;
  const auto measure = [&]() -> nlohmann::json {
    measured = true;
    const double seconds = time_extraction(dataset, index, spec);
    return {{"seconds", seconds},
            {"host", host_name()},
            {"measured_utc", utc_now()},
            {"threads", thread_count()}};
  };
  // A shard times only its own shapes; it neither waits for nor writes the others' timings.
  if (!shards_.owns(index)) {
    if (auto hit = cache_.load_json(stage, key)) return parse(*hit, true);
    return ExtractionTiming{};
  }
  if (retime_) {
    const nlohmann::json fresh = measure();
    cache_.store_json(stage, key, fresh);
    return parse(fresh, false);
  }
  const nlohmann::json entry = cache_.json(stage, key, measure);
  return parse(entry, !measured);
}

}  // namespace pr
