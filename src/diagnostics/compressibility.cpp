#include "diagnostics/compressibility.h"

#include <algorithm>
#include <limits>
#include <string>

#include "core/errors.h"

namespace pr {

namespace {

void check_shapes(const Mat& descriptors, const Spectrum& spectrum, const Vec& mass, const char* where) {
  if (descriptors.rows() != mass.size() || spectrum.vectors.rows() != mass.size())
    throw InvalidInputError(std::string(where) + ": descriptors have " + std::to_string(descriptors.rows()) +
                            " rows, mass " + std::to_string(mass.size()) + ", eigenvectors " +
                            std::to_string(spectrum.vectors.rows()) + " (need equal)");
  if (!(mass.array() > 0.0).all()) throw InvalidInputError(std::string(where) + ": mass must be positive");
  if (!descriptors.allFinite()) throw InvalidInputError(std::string(where) + ": descriptors contain NaN/Inf");
}

void check_k(int k, const Spectrum& spectrum, const char* where) {
  if (k < 1 || k > spectrum.vectors.cols())
    throw InvalidInputError(std::string(where) + ": k = " + std::to_string(k) + " outside [1, " +
                            std::to_string(spectrum.vectors.cols()) + "] (spectrum size)");
}

}  // namespace

CompressibilityResult spectral_compressibility(const Mat& descriptors, const Spectrum& spectrum,
                                               const SparseMatrix& stiffness, const Vec& mass,
                                               const std::vector<int>& ks) {
  check_shapes(descriptors, spectrum, mass, "spectral_compressibility");
  if (stiffness.rows() != mass.size() || stiffness.cols() != mass.size())
    throw InvalidInputError("spectral_compressibility: stiffness is " + std::to_string(stiffness.rows()) +
                            "x" + std::to_string(stiffness.cols()) + " for " + std::to_string(mass.size()) +
                            " vertices");
  if (ks.empty()) throw InvalidInputError("spectral_compressibility: no band sizes k given");
  for (int k : ks) check_k(k, spectrum, "spectral_compressibility");

  CompressibilityResult result;
  result.ks = ks;
  const double total_mass = mass.sum();
  std::vector<Vec> centred;
  for (Eigen::Index j = 0; j < descriptors.cols(); ++j) {
    const Vec d = descriptors.col(j);
    const Vec dc = d.array() - mass.dot(d) / total_mass;
    const double scale = std::max(1.0, d.cwiseAbs().maxCoeff());
    if (dc.cwiseAbs().maxCoeff() <= 1e-12 * scale) continue;
    result.channels.push_back(static_cast<int>(j));
    centred.push_back(dc);
  }
  const auto used = static_cast<Eigen::Index>(centred.size());
  result.channel_energy = Mat::Zero(used, static_cast<Eigen::Index>(ks.size()));
  result.channel_roughness = Vec::Zero(used);
  result.energy_fraction =
      Vec::Constant(static_cast<Eigen::Index>(ks.size()), std::numeric_limits<double>::quiet_NaN());
  result.roughness = std::numeric_limits<double>::quiet_NaN();
  if (used == 0) return result;

  for (Eigen::Index c = 0; c < used; ++c) {
    const Vec& dc = centred[static_cast<std::size_t>(c)];
    const Vec Mdc = mass.cwiseProduct(dc);
    const double energy = dc.dot(Mdc);
    const Vec coefficients = spectrum.vectors.transpose() * Mdc;  // M-orthonormal basis coordinates
    for (std::size_t q = 0; q < ks.size(); ++q)
      result.channel_energy(c, static_cast<Eigen::Index>(q)) =
          coefficients.head(ks[q]).squaredNorm() / energy;
    result.channel_roughness(c) = dc.dot(stiffness * dc) / energy;
  }
  result.energy_fraction = result.channel_energy.colwise().mean().transpose();
  result.roughness = result.channel_roughness.mean();
  return result;
}

Mat project_onto_spectrum(const Mat& descriptors, const Spectrum& spectrum, const Vec& mass, int k) {
  check_shapes(descriptors, spectrum, mass, "project_onto_spectrum");
  check_k(k, spectrum, "project_onto_spectrum");
  const auto Phi = spectrum.vectors.leftCols(k);
  return Phi * (Phi.transpose() * (mass.asDiagonal() * descriptors));
}

}  // namespace pr
