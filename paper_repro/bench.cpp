// paper_repro bench: times the hot stages on one mesh against their bare lower bounds, in one run,
// and reports ratios (absolute seconds vary between machines; ratios measured together do not).
//   DGM (complete descriptor: seeds, 4 factorisations, block solves, Eq. 2, moments) vs the bare
//   bound: 4 factorisations + 4 × 24-column block solves of the same systems with the same
//   factorisation; for both heat systems of docs/conventions.md#sign-of-l.
//   HKS / WKS / SI-HKS (48-eigenpair spectrum + signature) vs the bare 48-eigenpair eigensolve.
//   The tab:extended-timing methods (GMSD-HKS/WKS, HKS-Cheb, HKS-Pade, HKS-MR proxy), configured as
//   in experiments/descriptors.yaml, vs the eigen-based HKS of the same file, and DGM likewise.
//   Matching: functional-map fit + ZoomOut between the mesh and a stretched, shuffled copy, vs the
//   bare eigensolve.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/errors.h"
#include "core/fs.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "data/synthetic.h"
#include "descriptors/dgm.h"
#include "descriptors/spectral.h"
#include "matching/functional_map.h"
#include "matching/zoomout.h"
#include "mesh/geometry.h"
#include "mesh/io.h"
#include "operators/factorization.h"
#include "operators/spectrum.h"
#include "repro/config.h"
#include "repro/methods.h"
#include "repro/record.h"
#include "repro/registry.h"
#include "repro/workspace.h"

namespace pr::cli {
namespace {

double median_seconds(int repeats, const std::function<void()>& body) {
  body();  // warm-up: page faults, first-touch allocations
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    body();
    times.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

// The bare lower bound of the DGM field stage: assemble, factorise and block-solve each scale,
// with the same parallelism over scales as compute_dgm (so the ratio compares like with like).
void bare_field_stage(const ShapeGeometry& g, const DgmOptions& options, const std::vector<int>& seeds) {
  const int n = g.mesh.num_vertices();
  const double sign = options.heat.system == HeatSystem::as_written ? 1.0 : -1.0;
  const FactorizationKind kind = options.heat.system == HeatSystem::as_written
                                     ? options.heat.spd_factorization
                                     : options.heat.indefinite_factorization;
  SparseMatrix identity(n, n);
  identity.setIdentity();
  Mat rhs = Mat::Zero(n, static_cast<Eigen::Index>(seeds.size()));
  for (std::size_t i = 0; i < seeds.size(); ++i) rhs(seeds[i], static_cast<Eigen::Index>(i)) = 1.0;
  const SparseMatrix M = SparseMatrix(g.mass(MassType::barycentric).asDiagonal());
  parallel_for(options.heat.scales.size(), [&](std::size_t j) {
    const double t = options.heat.scales[j];
    const SparseMatrix A = M + (sign * t) * g.L + options.heat.epsilon * identity;
    const SparseFactorization factor(A, kind);
    const Mat u = factor.solve(rhs);
    if (!u.allFinite()) throw NumericalError("bench: non-finite solve");
  });
}

// Matching stage (tab:pyfm-correspondence and friends): fit_functional_map at k = 35 (pyFM notebook
// weights, 24 WKS columns) + ZoomOut 35 → 80 between the bench mesh and a stretched copy with
// shuffled vertex order, against the bare 48-eigenpair eigensolve of the same mesh. The 80-eigenpair
// spectra and descriptors are built outside the timed region.
nlohmann::json bench_matching(const ShapeGeometry& g, double t_eig, int repeats) {
  TriMesh stretched = g.mesh;
  stretched.V.col(0) *= 1.1;
  center_and_normalize_area(stretched);
  Rng rng(kDefaultSeed);
  const std::vector<int> order = random_permutation(stretched.num_vertices(), rng);
  std::vector<int> new_index(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) new_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  TriMesh shuffled;
  shuffled.V.resize(stretched.V.rows(), 3);
  for (std::size_t i = 0; i < order.size(); ++i) shuffled.V.row(static_cast<Eigen::Index>(i)) = stretched.V.row(order[i]);
  shuffled.F = stretched.F;
  for (Eigen::Index f = 0; f < shuffled.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) shuffled.F(f, c) = new_index[static_cast<std::size_t>(stretched.F(f, c))];
  const ShapeGeometry target = make_geometry(shuffled);

  SpectrumOptions basis;
  basis.count = 80;
  const Spectrum source_spectrum = compute_spectrum(g.L, g.mass(MassType::barycentric), basis);
  const Spectrum target_spectrum = compute_spectrum(target.L, target.mass(MassType::barycentric), basis);
  const Mat source_wks = wks(source_spectrum), target_wks = wks(target_spectrum);
  FunctionalMapOptions fit;
  fit.k_source = fit.k_target = 35;
  fit.w_descriptor = 1.0;
  fit.w_laplacian = 1e-2;
  fit.w_dcomm = 1e-1;
  ZoomOutOptions refine;
  refine.k_final = 80;
  std::vector<int> point_map;
  const double t_match = median_seconds(repeats, [&] {
    const Mat C = fit_functional_map(source_spectrum, g.mass(MassType::barycentric), source_wks, target_spectrum,
                                     target.mass(MassType::barycentric), target_wks, fit);
    point_map = zoomout(C, source_spectrum, target_spectrum, target.mass(MassType::barycentric), refine).point_map;
  });
  // Ground truth: target vertex i is source vertex order[i].
  std::size_t exact = 0;
  for (std::size_t i = 0; i < order.size(); ++i) exact += point_map[i] == order[i] ? 1 : 0;
  const double exact_fraction = static_cast<double>(exact) / static_cast<double>(order.size());
  std::cout << fmt::format("  {:<44} {:8.4f} s   ratio / eigensolve = {:.2f}   (exact vertex hits {:.3f})\n",
                           "fmap fit k=35 + ZoomOut 35->80 (WKS)", t_match, t_match / t_eig, exact_fraction);
  return {{"seconds", t_match}, {"ratio_to_eigensolve", t_match / t_eig}, {"exact_vertex_fraction", exact_fraction},
          {"fit_k", 35}, {"zoomout_k_final", 80}, {"target", "stretched x1.1, vertex order shuffled"}};
}

}  // namespace

int bench_command(const GlobalOptions& global, const BenchOptions& options) {
  TriMesh mesh;
  std::string source;
  if (!options.mesh.empty()) {
    mesh = load_mesh(options.mesh);
    center_and_normalize_area(mesh);
    source = options.mesh;
  } else {
    // FAUST's vertex count, on the synthetic humanoid (the paper's tab:efficiency reference).
    mesh = synthetic_benchmark_mesh(6890);
    source = "synthetic humanoid template";
  }
  const int repeats = std::max(1, options.repeats);
  nlohmann::json report = {{"mesh", source}, {"vertices", mesh.num_vertices()}, {"faces", mesh.num_faces()},
                           {"repeats", repeats}, {"threads", global.threads}};
  std::cout << fmt::format("bench: {} ({} vertices, {} faces), median of {} runs, {} threads\n", source,
                           mesh.num_vertices(), mesh.num_faces(), repeats, thread_count());

  ShapeGeometry g;
  const double t_operators = median_seconds(repeats, [&] { g = make_geometry(mesh); });
  std::cout << fmt::format("  {:<44} {:8.4f} s\n", "operators (cotan L, lumped M, edge graph)", t_operators);
  report["operators_seconds"] = t_operators;

  for (HeatSystem system : {HeatSystem::as_written, HeatSystem::paper}) {
    DgmOptions dgm;
    dgm.heat.system = system;
    const std::vector<int> seeds = farthest_point_seeds(g.mesh, g.graph, dgm.seed_count, dgm.seed_mode, dgm.random_seed);
    const double t_dgm = median_seconds(repeats, [&] {
      const DgmResult r = compute_dgm(g.mesh, g.L, g.mass(MassType::barycentric), g.graph, dgm);
      if (r.moments.rows() != g.mesh.num_vertices()) throw std::logic_error("bad DGM");
    });
    const double t_bound = median_seconds(repeats, [&] { bare_field_stage(g, dgm, seeds); });
    const std::string name = to_string(system);
    const std::string factor = to_string(system == HeatSystem::as_written ? dgm.heat.spd_factorization
                                                                           : dgm.heat.indefinite_factorization);
    std::cout << fmt::format("  {:<44} {:8.4f} s\n", "DGM complete, system=" + name, t_dgm);
    std::cout << fmt::format("  {:<44} {:8.4f} s   ratio DGM/bound = {:.2f}\n",
                             "bare bound (4 x " + factor + " + 96 solves)", t_bound, t_dgm / t_bound);
    report["dgm"][name] = {{"dgm_seconds", t_dgm}, {"bound_seconds", t_bound}, {"ratio", t_dgm / t_bound},
                           {"factorization", factor}};
  }

  SpectrumOptions spectrum_options;
  Spectrum spectrum;
  const double t_eig = median_seconds(repeats, [&] {
    spectrum = compute_spectrum(g.L, g.mass(MassType::barycentric), spectrum_options);
  });
  std::cout << fmt::format("  {:<44} {:8.4f} s\n", "bare eigensolve (48 eigenpairs)", t_eig);
  report["eigensolve_seconds"] = t_eig;
  report["matching"] = bench_matching(g, t_eig, repeats);
  const std::vector<std::pair<std::string, std::function<Mat(const Spectrum&)>>> signatures = {
      {"HKS", [](const Spectrum& s) { return hks(s); }},
      {"WKS", [](const Spectrum& s) { return wks(s); }},
      {"SI-HKS", [](const Spectrum& s) { return sihks(s); }}};
  for (const auto& [name, signature] : signatures) {
    const double t_full = median_seconds(repeats, [&] {
      const Spectrum s = compute_spectrum(g.L, g.mass(MassType::barycentric), spectrum_options);
      const Mat d = signature(s);
      if (d.rows() != g.mesh.num_vertices()) throw std::logic_error("bad signature");
    });
    std::cout << fmt::format("  {:<44} {:8.4f} s   ratio / eigensolve = {:.2f}\n", name + " (spectrum + signature)",
                             t_full, t_full / t_eig);
    report["spectral"][name] = {{"seconds", t_full}, {"ratio", t_full / t_eig}};
  }
  // The extraction of every tab:extended-timing method exactly as the tables configure it, against
  // the eigen-based HKS (spectrum + signature) of the same descriptors.yaml, from the built operators.
  const std::filesystem::path library_path = default_experiments_dir() / "descriptors.yaml";
  const ConfigNode library = ConfigNode::load_file(library_path);
  const auto time_named = [&](const std::string& name) {
    const DescriptorSpec spec = parse_descriptor_spec(library[name]);
    return median_seconds(repeats, [&] {
      const Mat d = compute_local_descriptor(g, spec, nullptr);
      if (d.rows() != g.mesh.num_vertices()) throw std::logic_error("bad descriptor " + name);
    });
  };
  const double t_hks = time_named("hks");
  std::cout << fmt::format("  {:<44} {:8.4f} s\n", "HKS as configured (descriptors.yaml: hks)", t_hks);
  report["extended"]["hks"] = {{"seconds", t_hks}, {"ratio_to_hks", 1.0}};
  for (const auto& [label, name] : std::vector<std::pair<std::string, std::string>>{
           {"DGM", "dgm"}, {"GMSD-HKS", "gmsd_hks"}, {"GMSD-WKS", "gmsd_wks"}, {"HKS-Cheb", "hks_cheb"},
           {"HKS-Pade", "hks_pade"}, {"HKS-MR proxy", "hks_mr"}}) {
    const double seconds = time_named(name);
    std::cout << fmt::format("  {:<44} {:8.4f} s   ratio / HKS = {:.2f}\n", label + " (descriptors.yaml: " + name + ")",
                             seconds, seconds / t_hks);
    report["extended"][name] = {{"seconds", seconds}, {"ratio_to_hks", seconds / t_hks}};
  }
  report["descriptor_library"] = library_path.string();
  report["environment"] = environment_report();
  if (!options.json.empty()) write_file_atomic(options.json, report.dump(2));
  return 0;
}

}  // namespace pr::cli
