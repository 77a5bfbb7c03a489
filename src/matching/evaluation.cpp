#include "matching/evaluation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "core/errors.h"
#include "matching/functional_map.h"
#include "mesh/geometry.h"
#include "retrieval/nearest.h"

namespace pr {
namespace {

void check_map(const std::vector<int>& map, std::size_t num_targets, int num_sources, const char* what) {
  if (map.size() != num_targets)
    throw InvalidInputError(std::string("geodesic_error: ") + what + " map has " +
                            std::to_string(map.size()) + " entries, expected one per target vertex (" +
                            std::to_string(num_targets) + ")");
  for (std::size_t t = 0; t < map.size(); ++t)
    if (map[t] < 0 || map[t] >= num_sources)
      throw InvalidInputError(std::string("geodesic_error: ") + what + " map entry " + std::to_string(t) +
                              " = " + std::to_string(map[t]) + " is not a source vertex (source has " +
                              std::to_string(num_sources) + ")");
}

}  // namespace

GeodesicErrorEvaluator::GeodesicErrorEvaluator(const TriMesh& source_mesh,
                                               const std::vector<int>& ground_truth,
                                               const GeodesicErrorOptions& options)
    : options_(options), num_source_vertices_(source_mesh.num_vertices()), ground_truth_(ground_truth) {
  if (options.max_samples < 0) throw InvalidInputError("geodesic_error: max_samples must be ≥ 0");
  if (!(options.hit_fraction >= 0.0)) throw InvalidInputError("geodesic_error: hit_fraction must be ≥ 0");
  if (ground_truth.empty()) throw InvalidInputError("geodesic_error: empty ground-truth map");
  // −1 marks a target vertex without ground truth (partial correspondences): never evaluated.
  std::vector<int> valid_targets;
  for (std::size_t t = 0; t < ground_truth.size(); ++t) {
    const int s = ground_truth[t];
    if (s == -1) continue;
    if (s < 0 || s >= num_source_vertices_)
      throw InvalidInputError("geodesic_error: ground-truth map entry " + std::to_string(t) + " = " +
                              std::to_string(s) + " is not a source vertex (source has " +
                              std::to_string(num_source_vertices_) + ")");
    valid_targets.push_back(static_cast<int>(t));
  }
  if (valid_targets.empty())
    throw InvalidInputError("geodesic_error: no target vertex has a ground-truth image");

  const int num_valid = static_cast<int>(valid_targets.size());
  if (options.max_samples == 0 || options.max_samples >= num_valid) {
    evaluated_targets_ = valid_targets;
  } else {
    Rng rng(options.seed);
    const std::vector<int> order = random_permutation(num_valid, rng);
    for (int i = 0; i < options.max_samples; ++i)
      evaluated_targets_.push_back(
          valid_targets[static_cast<std::size_t>(order[static_cast<std::size_t>(i)])]);
    std::sort(evaluated_targets_.begin(), evaluated_targets_.end());
  }

  // One heat-method solve per distinct ground-truth image, in ascending vertex order.
  std::map<int, int> column_of_source;
  for (const int t : evaluated_targets_)
    column_of_source.emplace(ground_truth[static_cast<std::size_t>(t)], 0);
  std::vector<int> sources;
  for (auto& [vertex, column] : column_of_source) {
    column = static_cast<int>(sources.size());
    sources.push_back(vertex);
  }
  distance_column_.reserve(evaluated_targets_.size());
  for (const int t : evaluated_targets_)
    distance_column_.push_back(column_of_source.at(ground_truth[static_cast<std::size_t>(t)]));

  HeatMethodSolver solver(source_mesh, options.mode);
  distances_ = solver.distances(sources);
  diameter_ = distances_.maxCoeff();
  sqrt_area_ = std::sqrt(surface_area(source_mesh));
  if (!(sqrt_area_ > 0.0)) throw InvalidInputError("geodesic_error: source mesh has zero area");
}

GeodesicErrorResult GeodesicErrorEvaluator::evaluate(const std::vector<int>& predicted) const {
  check_map(predicted, ground_truth_.size(), num_source_vertices_, "predicted");
  GeodesicErrorResult result;
  result.diameter = diameter_;
  result.sqrt_area = sqrt_area_;
  result.evaluated_targets = evaluated_targets_;
  result.errors.reserve(evaluated_targets_.size());
  const double threshold = options_.hit_fraction * diameter_;
  double sum = 0.0;
  int hits = 0;
  for (std::size_t i = 0; i < evaluated_targets_.size(); ++i) {
    const int t = evaluated_targets_[i];
    // Distances are from the ground-truth vertex; d(gt, gt) = 0 exactly (HeatMethodSolver).
    const double error = distances_(predicted[static_cast<std::size_t>(t)], distance_column_[i]);
    result.errors.push_back(error);
    sum += error;
    if (error <= threshold) ++hits;
  }
  const double count = static_cast<double>(evaluated_targets_.size());
  result.mean_error = sum / count / sqrt_area_;
  result.hit_rate = hits / count;
  return result;
}

GeodesicErrorResult geodesic_error(const TriMesh& source_mesh, const std::vector<int>& predicted,
                                   const std::vector<int>& ground_truth,
                                   const GeodesicErrorOptions& options) {
  return GeodesicErrorEvaluator(source_mesh, ground_truth, options).evaluate(predicted);
}

std::vector<int> nn_descriptor_map(const Mat& source_descriptors, const Mat& target_descriptors) {
  if (source_descriptors.cols() != target_descriptors.cols())
    throw InvalidInputError("nn_descriptor_map: source and target have different descriptor counts (" +
                            std::to_string(source_descriptors.cols()) + " vs " +
                            std::to_string(target_descriptors.cols()) + ")");
  return exact_nearest_rows(target_descriptors, source_descriptors);
}

Mat spectral_lowpass(const Spectrum& spectrum, const Vec& mass, const Mat& descriptors, int k) {
  const Eigen::Index n = spectrum.vectors.rows();
  if (k < 1 || k > spectrum.vectors.cols())
    throw InvalidInputError("spectral_lowpass: k=" + std::to_string(k) + " outside the basis of " +
                            std::to_string(spectrum.vectors.cols()) + " eigenfunctions");
  if (mass.size() != n || descriptors.rows() != n)
    throw InvalidInputError("spectral_lowpass: spectrum, mass and descriptors disagree on #V");
  const Mat basis = spectrum.vectors.leftCols(k);
  return basis * (basis.transpose() * (descriptors.array().colwise() * mass.array()).matrix());
}

}  // namespace pr
