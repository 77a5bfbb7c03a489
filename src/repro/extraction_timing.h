#pragma once
// Extraction-time measurements for the timing tables (tab:efficiency, `paper_repro bench`): one
// shape's descriptor computed from scratch, and that measurement cached with where and when it was made.
#include <cstddef>
#include <string>

#include "data/manifest.h"
#include "repro/methods.h"

namespace pr {

class Cache;
class DescriptorStore;
class GeometryCache;
class ShardPolicy;

// One cached extraction-time measurement (Workspace::extraction_timing).
struct ExtractionTiming {
  double seconds = 0;
  std::string host;          // where it was measured
  std::string measured_utc;  // when, ISO 8601
  int threads = 0;           // worker threads of the measuring process
  bool reused = false;       // read from the cache (false: measured by this call)
};

class ExtractionTimer {
 public:
  // `retime`: measure again and replace cached measurements instead of reusing them.
  ExtractionTimer(Cache& cache, GeometryCache& geometry, DescriptorStore& descriptors,
                  const ShardPolicy& shards, bool retime);

  // See Workspace::time_extraction and Workspace::extraction_timing.
  double time_extraction(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);
  ExtractionTiming extraction_timing(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec);

 private:
  Cache& cache_;
  GeometryCache& geometry_;
  DescriptorStore& descriptors_;
  const ShardPolicy& shards_;
  bool retime_;
};

}  // namespace pr
