#include "matching/functional_map.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.h"
#include "core/library_log.h"
#include "core/parallel.h"
#include "retrieval/nearest.h"

namespace pr {
namespace {

constexpr const char* kWhere = "fit_functional_map";

int clamp_basis(int requested, const Spectrum& spectrum, const char* name) {
  const int available = static_cast<int>(spectrum.vectors.cols());
  if (available < 1 || spectrum.values.size() != available)
    throw InvalidInputError(std::string(kWhere) + ": " + name + " spectrum is empty or inconsistent");
  if (requested < 1) throw InvalidInputError(std::string(kWhere) + ": " + name + " basis size must be ≥ 1");
  return std::min(requested, available);
}

void check_shape(const Spectrum& spectrum, const Vec& mass, const Mat& descriptors, const char* name) {
  const Eigen::Index n = spectrum.vectors.rows();
  if (mass.size() != n || descriptors.rows() != n)
    throw InvalidInputError(std::string(kWhere) + ": " + name +
                            " spectrum, mass and descriptors disagree on #V (" + std::to_string(n) + ", " +
                            std::to_string(mass.size()) + ", " + std::to_string(descriptors.rows()) + ")");
  if (descriptors.cols() < 1)
    throw InvalidInputError(std::string(kWhere) + ": " + name + " descriptors have no column");
  if (!descriptors.allFinite())
    throw InvalidInputError(std::string(kWhere) + ": " + name + " descriptors are not finite");
}

// Columns 0, step, 2·step, ... and, optionally, each divided by its M-norm √(dᵀ M d) (pyFM preprocess).
Mat prepare_descriptors(const Mat& descriptors, const Vec& mass, const FunctionalMapOptions& options,
                        const char* name) {
  const int step = options.descriptor_subsample;
  const int kept = static_cast<int>((descriptors.cols() + step - 1) / step);
  Mat out(descriptors.rows(), kept);
  for (int j = 0; j < kept; ++j) out.col(j) = descriptors.col(static_cast<Eigen::Index>(j) * step);
  if (options.normalize_descriptors) {
    for (int j = 0; j < kept; ++j) {
      const double norm = std::sqrt(out.col(j).dot(mass.cwiseProduct(out.col(j))));
      if (!(norm > 0.0))
        throw InvalidInputError(std::string(kWhere) + ": " + name + " descriptor column " +
                                std::to_string(static_cast<long long>(j) * step) + " is identically zero");
      out.col(j) /= norm;
    }
  }
  return out;
}

// Φᵀ M diag(d) Φ for one descriptor column d: the multiplication operator in the reduced basis.
Mat multiplication_operator(const Mat& basis, const Vec& mass, const Vec& d) {
  const Vec weights = mass.cwiseProduct(d);
  return basis.transpose() * (basis.array().colwise() * weights.array()).matrix();
}

// Ceres view of the energy over the free entries: every column of C but the first, column-major.
class FreeColumnsFunction final : public ceres::FirstOrderFunction {
 public:
  FreeColumnsFunction(const FunctionalMapEnergy& energy, const Mat& fixed_first_column)
      : energy_(energy), first_column_(fixed_first_column) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const int kt = energy_.k_target(), ks = energy_.k_source();
    Mat C(kt, ks);
    C.col(0) = first_column_;
    std::copy(parameters, parameters + NumParameters(), C.data() + kt);
    Mat grad;
    *cost = energy_.evaluate(C, gradient != nullptr ? &grad : nullptr);
    if (gradient != nullptr) std::copy(grad.data() + kt, grad.data() + grad.size(), gradient);
    return std::isfinite(*cost);
  }
  int NumParameters() const override { return energy_.k_target() * (energy_.k_source() - 1); }

 private:
  const FunctionalMapEnergy& energy_;
  Vec first_column_;
};

}  // namespace

FunctionalMapEnergy::FunctionalMapEnergy(const Spectrum& source, const Vec& source_mass,
                                         const Mat& source_descriptors, const Spectrum& target,
                                         const Vec& target_mass, const Mat& target_descriptors,
                                         const FunctionalMapOptions& options)
    : options_(options) {
  if (options.w_orient > 0.0)
    throw InvalidInputError(std::string(kWhere) + ": w_orient > 0 (orientation term) is not implemented");
  if (options.w_descriptor < 0.0 || options.w_laplacian < 0.0 || options.w_dcomm < 0.0)
    throw InvalidInputError(std::string(kWhere) + ": energy weights must be non-negative");
  if (options.descriptor_subsample < 1)
    throw InvalidInputError(std::string(kWhere) + ": descriptor_subsample must be ≥ 1");
  check_shape(source, source_mass, source_descriptors, "source");
  check_shape(target, target_mass, target_descriptors, "target");
  if (source_descriptors.cols() != target_descriptors.cols())
    throw InvalidInputError(std::string(kWhere) + ": source and target have different descriptor counts (" +
                            std::to_string(source_descriptors.cols()) + " vs " +
                            std::to_string(target_descriptors.cols()) + ")");
  k_source_ = clamp_basis(options.k_source, source, "source");
  k_target_ = clamp_basis(options.k_target, target, "target");

  const Mat phi_s = source.vectors.leftCols(k_source_);
  const Mat phi_t = target.vectors.leftCols(k_target_);
  const Mat desc_s = prepare_descriptors(source_descriptors, source_mass, options, "source");
  const Mat desc_t = prepare_descriptors(target_descriptors, target_mass, options, "target");
  projected_source_ = phi_s.transpose() * (desc_s.array().colwise() * source_mass.array()).matrix();
  projected_target_ = phi_t.transpose() * (desc_t.array().colwise() * target_mass.array()).matrix();

  // pyFM: ev_sqdiff = (λ_s[None,:k1] − λ_t[:k2,None])², divided by its sum (not its norm).
  eigen_sqdiff_.resize(k_target_, k_source_);
  for (int j = 0; j < k_source_; ++j)
    for (int i = 0; i < k_target_; ++i) {
      const double diff = source.values(j) - target.values(i);
      eigen_sqdiff_(i, j) = diff * diff;
    }
  const double total = eigen_sqdiff_.sum();
  if (total > 0.0) eigen_sqdiff_ /= total;  // 1×1 bases: the term is identically zero

  if (options.w_dcomm > 0.0) {
    const std::size_t p = static_cast<std::size_t>(desc_s.cols());
    source_ops_.resize(p);
    target_ops_.resize(p);
    parallel_for(p, [&](std::size_t d) {
      const auto col = static_cast<Eigen::Index>(d);
      source_ops_[d] = multiplication_operator(phi_s, source_mass, desc_s.col(col));
      target_ops_[d] = multiplication_operator(phi_t, target_mass, desc_t.col(col));
    });
    // Σ_d S_d² and Σ_d T_d² (index order): the squared terms of ‖C S_d − T_d C‖² need no per-d product.
    source_ops_squared_ = Mat::Zero(k_source_, k_source_);
    target_ops_squared_ = Mat::Zero(k_target_, k_target_);
    for (std::size_t d = 0; d < p; ++d) {
      source_ops_squared_.noalias() += source_ops_[d] * source_ops_[d];
      target_ops_squared_.noalias() += target_ops_[d] * target_ops_[d];
    }
  }

  const double area_s = source_mass.sum(), area_t = target_mass.sum();
  if (!(area_s > 0.0) || !(area_t > 0.0))
    throw InvalidInputError(std::string(kWhere) + ": mass must sum to a positive area");
  const double sign_product = source.vectors(0, 0) * target.vectors(0, 0);
  constant_coefficient_ = (sign_product < 0.0 ? -1.0 : 1.0) * std::sqrt(area_t / area_s);
}

// E = w_d·½‖CA − B‖² + w_l·½Σ C²∘W + w_c·½Σ_d ‖C S_d − T_d C‖²  (pyFM energy_func_std)
// dE/dC = w_d (CA − B)Aᵀ + w_l C∘W + w_c Σ_d (R_d S_dᵀ − T_dᵀ R_d),  R_d = C S_d − T_d C.
// With S_d, T_d symmetric the commutativity term expands to
//   ½Σ_d ‖R_d‖² = ½⟨C P + Q C, C⟩ − Σ_d ⟨T_d C S_d, C⟩,  gradient C P + Q C − 2 Σ_d T_d C S_d,
// P = Σ_d S_d², Q = Σ_d T_d²: two k³ products per descriptor instead of four (the k = 128 fits of
// tab:synchronized-seed-dgm are dominated by this term).
double FunctionalMapEnergy::evaluate(const Mat& C, Mat* gradient) const {
  if (C.rows() != k_target_ || C.cols() != k_source_)
    throw InvalidInputError("FunctionalMapEnergy::evaluate: C is " + std::to_string(C.rows()) + "×" +
                            std::to_string(C.cols()) + ", expected " + std::to_string(k_target_) + "×" +
                            std::to_string(k_source_));
  double energy = 0.0;
  if (gradient != nullptr) gradient->setZero(k_target_, k_source_);

  if (options_.w_descriptor > 0.0) {
    const Mat residual = C * projected_source_ - projected_target_;
    energy += options_.w_descriptor * 0.5 * residual.squaredNorm();
    if (gradient != nullptr)
      gradient->noalias() += options_.w_descriptor * residual * projected_source_.transpose();
  }
  if (options_.w_laplacian > 0.0) {
    const Mat weighted = C.cwiseProduct(eigen_sqdiff_);
    energy += options_.w_laplacian * 0.5 * weighted.cwiseProduct(C).sum();
    if (gradient != nullptr) *gradient += options_.w_laplacian * weighted;
  }
  if (options_.w_dcomm > 0.0 && !source_ops_.empty()) {
    const std::size_t p = source_ops_.size();
    std::vector<Mat> cross(p);
    // One slot per descriptor, summed in index order afterwards: thread-count independent.
    parallel_for(p, [&](std::size_t d) { cross[d].noalias() = (target_ops_[d] * C) * source_ops_[d]; });
    Mat cross_sum = Mat::Zero(k_target_, k_source_);
    for (std::size_t d = 0; d < p; ++d) cross_sum += cross[d];
    Mat squared = C * source_ops_squared_;
    squared.noalias() += target_ops_squared_ * C;
    energy += options_.w_dcomm * (0.5 * squared.cwiseProduct(C).sum() - cross_sum.cwiseProduct(C).sum());
    if (gradient != nullptr) *gradient += options_.w_dcomm * (squared - 2.0 * cross_sum);
  }
  return energy;
}

Mat fit_functional_map(const Spectrum& source, const Vec& source_mass, const Mat& source_descriptors,
                       const Spectrum& target, const Vec& target_mass, const Mat& target_descriptors,
                       const FunctionalMapOptions& options, FunctionalMapFitSummary* summary) {
  if (options.max_iterations < 0)
    throw InvalidInputError(std::string(kWhere) + ": max_iterations must be ≥ 0");
  if (options.lbfgs_rank < 1) throw InvalidInputError(std::string(kWhere) + ": lbfgs_rank must be ≥ 1");
  const FunctionalMapEnergy energy(source, source_mass, source_descriptors, target, target_mass,
                                   target_descriptors, options);
  const int kt = energy.k_target(), ks = energy.k_source();
  Mat C = options.init == FunctionalMapInit::identity ? Mat(Mat::Identity(kt, ks)) : Mat(Mat::Zero(kt, ks));
  C.col(0).setZero();
  C(0, 0) = energy.constant_coefficient();
  if (summary != nullptr) {
    *summary = FunctionalMapFitSummary{};
    summary->initial_energy = summary->final_energy = energy.evaluate(C);
  }
  if (ks == 1 || options.max_iterations == 0) {
    if (summary != nullptr)
      summary->message = ks == 1 ? "1-column map: nothing to optimise" : "max_iterations = 0";
    return C;
  }

  init_library_logging();  // Ceres logs through glog: counted, not printed
  ceres::GradientProblemSolver::Options solver_options;
  solver_options.line_search_direction_type = ceres::LBFGS;
  solver_options.max_lbfgs_rank = options.lbfgs_rank;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = 1e-12;  // stop on the energy/gradient rules, as scipy does
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;

  Vec parameters(static_cast<Eigen::Index>(kt) * (ks - 1));
  std::copy(C.data() + kt, C.data() + C.size(), parameters.data());
  const ceres::GradientProblem problem(new FreeColumnsFunction(energy, C.col(0)));  // takes ownership
  ceres::GradientProblemSolver::Summary ceres_summary;
  ceres::Solve(solver_options, problem, parameters.data(), &ceres_summary);
  if (ceres_summary.termination_type == ceres::FAILURE ||
      ceres_summary.termination_type == ceres::USER_FAILURE || !parameters.allFinite())
    throw NumericalError(std::string(kWhere) + ": Ceres LBFGS failed: " + ceres_summary.message);
  std::copy(parameters.data(), parameters.data() + parameters.size(), C.data() + kt);
  if (summary != nullptr) {
    summary->final_energy = energy.evaluate(C);
    summary->iterations =
        static_cast<int>(ceres_summary.iterations.size()) - 1;  // entry 0 is the start point
    summary->converged = ceres_summary.termination_type == ceres::CONVERGENCE;
    summary->message = ceres_summary.message;
  }
  return C;
}

std::vector<int> point_map_from_fmap(const Mat& C, const Spectrum& source, const Spectrum& target) {
  const Eigen::Index kt = C.rows(), ks = C.cols();
  if (kt < 1 || ks < 1 || ks > source.vectors.cols() || kt > target.vectors.cols())
    throw InvalidInputError("point_map_from_fmap: C is " + std::to_string(kt) + "×" + std::to_string(ks) +
                            " (k_target×k_source) but the bases have " +
                            std::to_string(target.vectors.cols()) + " (target) and " +
                            std::to_string(source.vectors.cols()) + " (source) vectors");
  // Rows of Φ_s Cᵀ are the source delta functions carried into the target basis (pyFM FM_to_p2p).
  const Mat embedded_source = source.vectors.leftCols(ks) * C.transpose();  // #V_s × k_t
  return exact_nearest_rows(target.vectors.leftCols(kt), embedded_source);
}

Mat fmap_from_point_map(const std::vector<int>& p2p, const Spectrum& source, const Spectrum& target,
                        const Vec& target_mass, int k_source, int k_target) {
  const Eigen::Index nt = target.vectors.rows(), ns = source.vectors.rows();
  if (static_cast<Eigen::Index>(p2p.size()) != nt)
    throw InvalidInputError("fmap_from_point_map: point map has " + std::to_string(p2p.size()) +
                            " entries, expected one per target vertex (" + std::to_string(nt) + ")");
  if (target_mass.size() != nt)
    throw InvalidInputError("fmap_from_point_map: target mass has " + std::to_string(target_mass.size()) +
                            " entries, target has " + std::to_string(nt) + " vertices");
  if (k_source < 1 || k_target < 1 || k_source > source.vectors.cols() || k_target > target.vectors.cols())
    throw InvalidInputError("fmap_from_point_map: k_source=" + std::to_string(k_source) +
                            ", k_target=" + std::to_string(k_target) + " outside the bases (" +
                            std::to_string(source.vectors.cols()) + ", " +
                            std::to_string(target.vectors.cols()) + ")");
  Mat pulled(nt, k_source);  // Π Φ_s: row t is source row p2p[t]
  for (Eigen::Index t = 0; t < nt; ++t) {
    const int s = p2p[static_cast<std::size_t>(t)];
    if (s < 0 || s >= ns)
      throw InvalidInputError("fmap_from_point_map: entry " + std::to_string(t) + " = " + std::to_string(s) +
                              " is not a source vertex (source has " + std::to_string(ns) + ")");
    pulled.row(t) = source.vectors.row(s).head(k_source);
  }
  return target.vectors.leftCols(k_target).transpose() *
         (pulled.array().colwise() * target_mass.array()).matrix();
}

}  // namespace pr
