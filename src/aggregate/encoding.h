#pragma once
// Global encoding of a set of shapes: pooling or VLAD, optionally followed by PCA. The codebook and
// the projection are fitted models: fitted on the shapes of a fitting split, then applied unchanged
// to any shapes (the frozen-codebook protocol of the robustness tables uses exactly this).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aggregate/kmeans.h"
#include "aggregate/pca.h"
#include "aggregate/vlad.h"
#include "core/types.h"

namespace pr {

enum class AggregationKind { pooling, vlad };
std::string to_string(AggregationKind kind);

struct AggregationProtocol {
  AggregationKind kind = AggregationKind::vlad;
  KMeansOptions kmeans;  // clusters 16, seed 13
  VladOptions vlad;
  // Vertices sampled per fitting shape for the k-means fit (0 = all). Sampling draws from
  // Rng(sample_seed).split(shape index), so it is independent of thread count and shape order.
  int samples_per_shape = 1000;
  std::uint64_t sample_seed = 13;
  int pca_dimensions = 0;  // 0 = no projection; paper fair runs: 96
  bool pca_whiten = false;
};

struct FittedEncoder {
  AggregationProtocol protocol;
  std::optional<KMeansModel> codebook;               // VLAD only
  std::optional<PcaModel> pca;                       // when pca_dimensions > 0
  Vec encode_raw(const Mat& local) const;            // pooling/VLAD code of one shape (no PCA)
  Mat encode(const std::vector<Mat>& locals) const;  // rows = shapes, after PCA if fitted
};

// Fits the codebook on the sampled vertices of the fitting shapes (all shapes if fit is empty),
// then the PCA on the fitting shapes' codes. The same as fit_codebook then fit_projection.
FittedEncoder fit_encoder(const std::vector<Mat>& locals, const std::vector<int>& fit,
                          const AggregationProtocol& protocol);

// The two fitted stages of fit_encoder on their own, so each can be a cache entry (a PCA sweep
// refits only the projection). fit_codebook: the k-means codebook (VLAD; empty for pooling).
std::optional<KMeansModel> fit_codebook(const std::vector<Mat>& locals, const std::vector<int>& fit,
                                        const AggregationProtocol& protocol);
// The PCA of the fitting shapes' codes under `unprojected` (an encoder without PCA); empty when
// protocol.pca_dimensions is 0.
std::optional<PcaModel> fit_projection(const FittedEncoder& unprojected, const std::vector<Mat>& locals,
                                       const std::vector<int>& fit);

}  // namespace pr
