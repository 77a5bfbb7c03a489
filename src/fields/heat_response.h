#pragma once
// Eq. 1: (M + tL + εI) u_{s,t} = e_s, one factorisation per scale, block solves over seeds, and
// Eq. 2, the Varadhan-style transform to a distance-like field.
#include <memory>
#include <string>
#include <vector>

#include "core/types.h"
#include "operators/factorization.h"

namespace pr {

// The sign of L in Eq. 1 (docs/conventions.md#sign-of-l).
enum class HeatSystem {
  as_written,  // M + t·L_psd + εI: SPD (the Notation section's stiffness L), CHOLMOD supernodal
  paper,       // M − t·L_psd + εI: indefinite (libigl-sign cotmatrix), reproduces the paper's
               // negative-response diagnostics; singular when 1/t is an eigenvalue of (L, M)
};
std::string to_string(HeatSystem system);
HeatSystem heat_system_from_string(const std::string& name);

struct HeatResponseOptions {
  std::vector<double> scales{0.01, 0.03, 0.07, 0.15};  // paper: four DGM scales
  double epsilon = 1e-8;                                // paper: ε = 1e-8
  HeatSystem system = HeatSystem::as_written;
  int steps = 1;  // >1: sequential implicit steps u_{j+1} = A⁻¹ (M u_j), u_1 = A⁻¹ e_s
  // The factorisation each system needs: SPD → cholmod_supernodal, indefinite → umfpack_lu.
  FactorizationKind spd_factorization = FactorizationKind::cholmod_supernodal;
  FactorizationKind indefinite_factorization = FactorizationKind::umfpack_lu;
};

struct RawResponseStats {
  double negative_fraction = 0;  // fraction of entries < 0 (before clipping)
  double min = 0;
  double max = 0;
};

class HeatResponseSolver {
 public:
  // Factorises the system matrix once per scale (in parallel across scales).
  HeatResponseSolver(const SparseMatrix& L, const Vec& mass, HeatResponseOptions options);
  ~HeatResponseSolver();
  HeatResponseSolver(HeatResponseSolver&&) noexcept;

  const HeatResponseOptions& options() const { return options_; }
  int num_scales() const { return static_cast<int>(options_.scales.size()); }
  // Raw responses for scale index j: #V×k, column i solves the system with RHS e_{seeds[i]}.
  Mat raw_responses(int scale_index, const std::vector<int>& seeds) const;

 private:
  HeatResponseOptions options_;
  Vec mass_;
  std::vector<SparseFactorization> factors_;
};

// Eq. 2 in place, column by column: ψ = −log([u]₊/(max u + 1e-12) + 1e-12),
// φ = (ψ − min ψ)/(q95(ψ − min ψ) + 1e-12). q95 uses linear interpolation between order
// statistics (numpy's default percentile).
void varadhan_transform(Mat& responses);
double quantile_linear(const Vec& values, double q);

RawResponseStats raw_response_stats(const Mat& responses);

}  // namespace pr
