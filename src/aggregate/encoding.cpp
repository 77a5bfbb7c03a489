#include "aggregate/encoding.h"

#include <algorithm>
#include <numeric>

#include "aggregate/pooling.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "core/rng.h"

namespace pr {

std::string to_string(AggregationKind kind) { return kind == AggregationKind::vlad ? "vlad" : "pooling"; }

Vec FittedEncoder::encode_raw(const Mat& local) const {
  if (protocol.kind == AggregationKind::pooling) return pool_mean_std_max(local);
  return vlad_encode(*codebook, local, protocol.vlad);
}

Mat FittedEncoder::encode(const std::vector<Mat>& locals) const {
  if (locals.empty()) return Mat();
  std::vector<Vec> codes(locals.size());
  parallel_for(locals.size(), [&](std::size_t i) { codes[i] = encode_raw(locals[i]); });
  Mat stacked(static_cast<Eigen::Index>(codes.size()), codes.front().size());
  for (std::size_t i = 0; i < codes.size(); ++i)
    stacked.row(static_cast<Eigen::Index>(i)) = codes[i].transpose();
  return pca ? pca->transform(stacked) : stacked;
}

namespace {

std::vector<int> fitting_shapes(const std::vector<Mat>& locals, const std::vector<int>& fit) {
  if (locals.empty()) throw InvalidInputError("fit_encoder: no shapes");
  if (!fit.empty()) return fit;
  std::vector<int> all(locals.size());
  std::iota(all.begin(), all.end(), 0);
  return all;
}

}  // namespace

std::optional<KMeansModel> fit_codebook(const std::vector<Mat>& locals, const std::vector<int>& fit_in,
                                        const AggregationProtocol& protocol) {
  const std::vector<int> fit = fitting_shapes(locals, fit_in);
  if (protocol.kind != AggregationKind::vlad) return std::nullopt;
  // Sample rows of each fitting shape; each shape draws from its own stream.
  const Rng base(protocol.sample_seed);
  std::vector<std::vector<int>> rows(fit.size());
  Eigen::Index total = 0;
  for (std::size_t j = 0; j < fit.size(); ++j) {
    const int n = static_cast<int>(locals[static_cast<std::size_t>(fit[j])].rows());
    if (protocol.samples_per_shape <= 0 || protocol.samples_per_shape >= n) {
      rows[j].resize(static_cast<std::size_t>(n));
      std::iota(rows[j].begin(), rows[j].end(), 0);
    } else {
      Rng rng = base.split(static_cast<std::uint64_t>(fit[j]));
      std::vector<int> perm = random_permutation(n, rng);
      perm.resize(static_cast<std::size_t>(protocol.samples_per_shape));
      std::sort(perm.begin(), perm.end());
      rows[j] = std::move(perm);
    }
    total += static_cast<Eigen::Index>(rows[j].size());
  }
  const Eigen::Index dims = locals[static_cast<std::size_t>(fit[0])].cols();
  Mat sample(total, dims);
  Eigen::Index at = 0;
  for (std::size_t j = 0; j < fit.size(); ++j) {
    const Mat& X = locals[static_cast<std::size_t>(fit[j])];
    for (int r : rows[j]) sample.row(at++) = X.row(r);
  }
  return kmeans_fit(sample, protocol.kmeans);
}

std::optional<PcaModel> fit_projection(const FittedEncoder& unprojected, const std::vector<Mat>& locals,
                                       const std::vector<int>& fit_in) {
  const std::vector<int> fit = fitting_shapes(locals, fit_in);
  if (unprojected.protocol.pca_dimensions <= 0) return std::nullopt;
  FittedEncoder raw = unprojected;  // codes before projection
  raw.pca.reset();
  std::vector<Mat> fit_locals;
  for (int i : fit) fit_locals.push_back(locals[static_cast<std::size_t>(i)]);
  const Mat codes = raw.encode(fit_locals);
  return pca_fit(codes, PcaOptions{unprojected.protocol.pca_dimensions, unprojected.protocol.pca_whiten});
}

FittedEncoder fit_encoder(const std::vector<Mat>& locals, const std::vector<int>& fit,
                          const AggregationProtocol& protocol) {
  FittedEncoder encoder;
  encoder.protocol = protocol;
  encoder.codebook = fit_codebook(locals, fit, protocol);
  encoder.pca = fit_projection(encoder, locals, fit);
  return encoder;
}

}  // namespace pr
