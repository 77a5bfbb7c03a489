// paper_repro bench: times the hot stages on one mesh against bare lower bounds (or baselines)
// measured in the same run, and reports ratios (absolute seconds vary between machines; ratios
// measured together do not). Besides the human table it prints one machine-readable line per stage,
//   stage=<name> median_s=<x> bound_s=<y> ratio=<x/y> peak_rss_mb=<m>
// (bound_s and ratio are nan for a stage without a reference), so scripts can collect the ratios.
//   DGM (complete descriptor: seeds, analysis, 4 factorisations, checked block solves, Eq. 2,
//   moments) for both heat systems of docs/conventions.md#sign-of-l against the bare bound of its
//   factorisation, written straight on CHOLMOD's C API: analyse the shared pattern once, then
//   4 × (numeric factorisation + one 24-column block solve); the LDLᵀ bound against the SPD one,
//   and UMFPACK LU (4 × (LU + block solve), the indefinite system's fallback) against the LDLᵀ bound;
//   the multifrontal MUMPS LDLᵀ bound (one analysis, 4 × (factorisation + block solve)) against the
//   simplicial one, and DGM `paper` with mumps_ldlt against the MUMPS bound. The default path (the
//   heat.mumps_min_vertices size rule picks one of the two kinds by the vertex count): its bound
//   against the SPD one and DGM `paper` against it, so one run gives the default's ratios.
//   HKS / WKS / SI-HKS (48-eigenpair spectrum + signature) vs the bare 48-eigenpair eigensolve.
//   Matching: functional-map fit + ZoomOut between the mesh and a stretched, shuffled copy; ZoomOut
//   and its nearest-neighbour searches against the brute-force scan; fits at k = 64 and 128.
//   The tab:extended-timing methods, configured as in experiments/descriptors.yaml, vs that file's HKS.
#include "mesh/openmesh.h"  // first: MeshIO.hh before OpenMesh's kernel and tool headers

#include <cholmod.h>
#include <dlfcn.h>
#include <dmumps_c.h>
#include <fmt/core.h>
#include <sys/resource.h>
#include <time.h>
#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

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
#include "retrieval/nearest.h"

namespace pr::cli {
namespace {

constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

// Wall-clock and process CPU seconds of one stage. On a shared machine the wall time includes the
// time other processes held the cores; the CPU time (all threads) does not.
struct Timing {
  double wall = kNotAvailable;
  double cpu = kNotAvailable;
};

double process_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// Medians (each on its own) over `repeats` runs after one warm-up run.
Timing median_seconds(int repeats, const std::function<void()>& body) {
  body();  // warm-up: page faults, first-touch allocations
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = process_cpu_seconds();
    body();
    cpu.push_back(process_cpu_seconds() - cpu_start);
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

// Peak resident memory per stage: Linux resets the VmHWM counter on `echo 5 > /proc/self/clear_refs`.
// Without that (other kernels, restricted /proc) the peak is the process's so far (getrusage).
class PeakMemory {
 public:
  void reset() {
    std::ofstream clear("/proc/self/clear_refs");
    resettable_ = static_cast<bool>(clear << "5") && static_cast<bool>(clear.flush());
  }
  double megabytes() const {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;
  }
  bool resettable() const { return resettable_; }

 private:
  bool resettable_ = false;
};

struct StageLine {
  std::string name;
  Timing median, bound;
  double peak_mb = 0;
};

// The human table (printed as stages finish), the machine lines (printed together at the end) and
// the JSON report.
class BenchReport {
 public:
  explicit BenchReport(nlohmann::json& json) : json_(json) {}
  void start_stage() { memory_.reset(); }
  // A stage of `median` seconds against `bound` seconds of `bound_label` (nan: no reference).
  void stage(const std::string& name, const std::string& label, Timing median,
             const std::string& bound_label = "", Timing bound = {}, const std::string& note = "") {
    const StageLine line{name, median, bound, memory_.megabytes()};
    lines_.push_back(line);
    std::string text = fmt::format("  {:<52} {:8.4f} s (CPU {:7.4f} s)", label, median.wall, median.cpu);
    if (!std::isnan(bound.wall))
      text += fmt::format("   ratio / {} = {:.2f} (CPU {:.2f})", bound_label, median.wall / bound.wall,
                          median.cpu / bound.cpu);
    text += fmt::format("   peak {:.0f} MB", line.peak_mb);
    if (!note.empty()) text += "   " + note;
    std::cout << text << "\n";
    nlohmann::json entry = {{"seconds", median.wall},
                            {"cpu_seconds", median.cpu},
                            {"label", label},
                            {"peak_rss_mb", line.peak_mb}};
    if (!std::isnan(bound.wall))
      entry.update({{"bound", bound_label},
                    {"bound_seconds", bound.wall},
                    {"bound_cpu_seconds", bound.cpu},
                    {"ratio", median.wall / bound.wall},
                    {"cpu_ratio", median.cpu / bound.cpu}});
    json_["stages"][name] = entry;
  }
  void print_machine_lines() const {
    std::cout << "machine-readable (wall medians; cpu_ = process CPU seconds, all threads; peak_rss_mb: "
              << (memory_.resettable() ? "per stage" : "process peak so far") << "):\n";
    for (const StageLine& line : lines_)
      std::cout << fmt::format(
          "stage={} median_s={:.6g} bound_s={:.6g} ratio={:.4g} cpu_median_s={:.6g} cpu_bound_s={:.6g} "
          "cpu_ratio={:.4g} "
          "peak_rss_mb={:.1f}\n",
          line.name, line.median.wall, line.bound.wall, line.median.wall / line.bound.wall, line.median.cpu,
          line.bound.cpu, line.median.cpu / line.bound.cpu, line.peak_mb);
  }

 private:
  nlohmann::json& json_;
  PeakMemory memory_;
  std::vector<StageLine> lines_;
};

// `levels` rounds of Loop subdivision (OpenMesh's LoopT): ×4 faces per round, for the scale runs.
TriMesh loop_subdivide(const TriMesh& mesh, int levels) {
  OpenMeshTriMesh om = to_openmesh(mesh, "bench --subdivide");
  OpenMesh::Subdivider::Uniform::LoopT<OpenMeshTriMesh, double> loop;
  const bool subdivided = loop.attach(om) && loop(static_cast<std::size_t>(levels));
  loop.detach();
  if (!subdivided) throw MeshError("bench --subdivide", "OpenMesh Loop subdivision failed");
  return from_openmesh(om);
}

// The Eq. 1 matrices of every DGM scale, assembled outside the timed bounds.
std::vector<SparseMatrix> heat_matrices(const ShapeGeometry& g, const DgmOptions& options) {
  std::vector<SparseMatrix> matrices;
  const HeatSystems systems(g.L, g.mass(MassType::barycentric), options.heat);
  for (int j = 0; j < systems.num_scales(); ++j) matrices.push_back(systems.matrix(j));
  return matrices;
}

Mat seed_rhs(int n, const std::vector<int>& seeds) {
  Mat rhs = Mat::Zero(n, static_cast<Eigen::Index>(seeds.size()));
  for (std::size_t i = 0; i < seeds.size(); ++i) rhs(seeds[i], static_cast<Eigen::Index>(i)) = 1.0;
  return rhs;
}

void start_common(cholmod_common& common, bool supernodal) {
  cholmod_start(&common);
  common.nmethods = 1;
  common.method[0].ordering = CHOLMOD_AMD;
  common.print = 0;
  common.supernodal = supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  common.final_asis = 1;
  common.final_ll = 0;
}

// As SparseFactorization does before each supernodal factorisation: CHOLMOD's OpenMP regions on the
// calling thread only (their spinning team would otherwise count as work). Looked up at run time.
void serialize_openmp_on_this_thread() {
  using SetLevels = void (*)(int);
  static const auto set_levels =
      reinterpret_cast<SetLevels>(::dlsym(RTLD_DEFAULT, "omp_set_max_active_levels"));
  if (set_levels != nullptr) set_levels(0);
}

// The bare bound of DGM's Eq. 1 stage on CHOLMOD's C API: analyse the shared pattern once, then
// per scale — in parallel over scales, as compute_dgm — copy the symbolic factor, factorise and
// solve all seeds as one block. supernodal: LLᵀ (SPD); else simplicial LDLᵀ. Threads as in
// SparseFactorization: one BLAS thread and no OpenMP team (whose spinning would count as work).
void cholmod_bound(const std::vector<SparseMatrix>& matrices, const Mat& rhs, bool supernodal) {
  limit_blas_threads();
  cholmod_common common;
  start_common(common, supernodal);
  cholmod_sparse pattern = cholmod_lower_view(matrices.front());
  cholmod_factor* symbolic = cholmod_analyze(&pattern, &common);
  if (symbolic == nullptr) throw NumericalError("bench: cholmod_analyze failed");
  parallel_for(matrices.size(), [&](std::size_t j) {
    serialize_openmp_on_this_thread();
    cholmod_common local;
    start_common(local, supernodal);
    cholmod_factor* factor = cholmod_copy_factor(symbolic, &local);
    cholmod_sparse A = cholmod_lower_view(matrices[j]);
    cholmod_factorize(&A, factor, &local);
    cholmod_dense b;
    std::memset(&b, 0, sizeof b);
    b.nrow = static_cast<std::size_t>(rhs.rows());
    b.ncol = static_cast<std::size_t>(rhs.cols());
    b.nzmax = b.nrow * b.ncol;
    b.d = b.nrow;
    b.x = const_cast<double*>(rhs.data());
    b.xtype = CHOLMOD_REAL;
    b.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* x = cholmod_solve(CHOLMOD_A, factor, &b, &local);
    const bool ok = local.status == CHOLMOD_OK && x != nullptr;
    cholmod_free_dense(&x, &local);
    cholmod_free_factor(&factor, &local);
    cholmod_finish(&local);
    if (!ok) throw NumericalError("bench: CHOLMOD bound factorisation failed");
  });
  cholmod_free_factor(&symbolic, &common);
  cholmod_finish(&common);
}

// UMFPACK LU (its own analysis per matrix) + block solve, in parallel over scales.
void umfpack_bound(const std::vector<SparseMatrix>& matrices, const Mat& rhs) {
  parallel_for(matrices.size(), [&](std::size_t j) {
    Eigen::UmfPackLU<SparseMatrix> lu(matrices[j]);
    const Mat x = lu.solve(rhs);
    if (lu.info() != Eigen::Success || !x.allFinite()) throw NumericalError("bench: UMFPACK bound failed");
  });
}

// The bare bound of a multifrontal symmetric-indefinite LDLᵀ on MUMPS's C API (sequential MUMPS,
// SYM = 2, AMD, no scaling, as SparseFactorization's mumps_ldlt): one instance, the pattern
// analysed once, then per scale numeric factorisation + one block solve. Sequential over scales:
// MUMPS instances may not run concurrently (Fortran module state), so this is the bound at any
// thread count. One BLAS thread, as everywhere.
void mumps_bound(const std::vector<SparseMatrix>& matrices, const Mat& rhs) {
  limit_blas_threads();
  const SparseMatrix& pattern = matrices.front();
  std::vector<int> rows, cols, positions;
  for (int j = 0; j < pattern.outerSize(); ++j)
    for (int k = pattern.outerIndexPtr()[j]; k < pattern.outerIndexPtr()[j + 1]; ++k)
      if (pattern.innerIndexPtr()[k] >= j) {
        rows.push_back(pattern.innerIndexPtr()[k] + 1);
        cols.push_back(j + 1);
        positions.push_back(k);
      }
  std::vector<double> values(positions.size(), 0.0);
  DMUMPS_STRUC_C id;
  std::memset(&id, 0, sizeof id);
  id.comm_fortran = -987654;
  id.par = 1;
  id.sym = 2;
  id.job = -1;
  dmumps_c(&id);
  id.icntl[0] = id.icntl[1] = id.icntl[2] = -1;
  id.icntl[3] = 0;
  id.icntl[6] = 0;    // ICNTL(7): AMD
  id.icntl[7] = 0;    // ICNTL(8): no scaling
  id.icntl[11] = 1;   // ICNTL(12): plain ordering
  id.icntl[13] = 50;  // ICNTL(14): workspace margin
  id.n = static_cast<int>(pattern.rows());
  id.nnz = static_cast<MUMPS_INT8>(rows.size());
  id.irn = rows.data();
  id.jcn = cols.data();
  id.a = values.data();
  id.job = 1;
  dmumps_c(&id);
  bool ok = id.info[0] >= 0;
  Mat x;
  for (std::size_t j = 0; j < matrices.size() && ok; ++j) {
    for (std::size_t p = 0; p < values.size(); ++p) values[p] = matrices[j].valuePtr()[positions[p]];
    id.job = 2;
    dmumps_c(&id);
    x = rhs;
    id.rhs = x.data();
    id.nrhs = static_cast<int>(x.cols());
    id.lrhs = static_cast<int>(x.rows());
    id.job = 3;
    if (id.info[0] >= 0) dmumps_c(&id);
    ok = id.info[0] >= 0 && x.allFinite();
  }
  const int info = id.info[0];
  id.job = -2;
  dmumps_c(&id);
  if (!ok) throw NumericalError("bench: MUMPS bound failed (INFO(1) = " + std::to_string(info) + ")");
}

// DGM for both heat systems against their bounds.
void bench_dgm(const ShapeGeometry& g, int repeats, BenchReport& report, nlohmann::json& json) {
  DgmOptions as_written, paper_default;
  paper_default.heat.system = HeatSystem::paper;
  DgmOptions paper = paper_default;  // the LDL' stages: cholmod_ldlt at every size
  paper.heat.mumps_min_vertices = 0;
  const std::vector<int> seeds = farthest_point_seeds(g.mesh, g.graph, as_written.seed_count,
                                                      as_written.seed_mode, as_written.random_seed);
  const Mat rhs = seed_rhs(g.mesh.num_vertices(), seeds);
  const std::vector<SparseMatrix> spd = heat_matrices(g, as_written), indefinite = heat_matrices(g, paper);
  const auto time_dgm = [&](const DgmOptions& options, std::vector<HeatSolveReport>& solves) {
    return median_seconds(repeats, [&] {
      const DgmResult r = compute_dgm(g.mesh, g.L, g.mass(MassType::barycentric), g.graph, options);
      if (r.moments.rows() != g.mesh.num_vertices()) throw std::logic_error("bad DGM");
      solves = r.heat_solves;
    });
  };
  report.start_stage();
  const Timing spd_bound = median_seconds(repeats, [&] { cholmod_bound(spd, rhs, true); });
  report.stage("spd_bound", "SPD bound (analyse + 4 x (supernodal LL' + 24-col solve))", spd_bound);
  report.start_stage();
  std::vector<HeatSolveReport> spd_solves;
  const Timing t_spd = time_dgm(as_written, spd_solves);
  report.stage("dgm_as_written", "DGM complete, system=as_written (supernodal)", t_spd, "SPD bound",
               spd_bound);
  report.start_stage();
  const Timing ldlt_bound = median_seconds(repeats, [&] { cholmod_bound(indefinite, rhs, false); });
  report.stage("ldlt_bound", "LDL' bound (analyse + 4 x (simplicial LDL' + 24-col solve))", ldlt_bound,
               "SPD bound", spd_bound);
  report.start_stage();
  std::vector<HeatSolveReport> paper_solves;
  const Timing t_paper = time_dgm(paper, paper_solves);
  int fallbacks = 0;
  double worst_error = 0;
  for (const HeatSolveReport& s : paper_solves) {
    fallbacks += s.lu_fallback ? 1 : 0;
    worst_error = std::max(worst_error, s.backward_error);
  }
  report.stage("dgm_paper", "DGM complete, system=paper (checked LDL')", t_paper, "LDL' bound", ldlt_bound,
               fmt::format("(LU fallbacks {}/{}, max backward error {:.1e})", fallbacks, paper_solves.size(),
                           worst_error));
  report.start_stage();
  const Timing mumps_ldlt_bound = median_seconds(repeats, [&] { mumps_bound(indefinite, rhs); });
  report.stage("mumps_bound", "MUMPS bound (analyse + 4 x (multifrontal LDL' + 24-col solve))",
               mumps_ldlt_bound, "LDL' bound", ldlt_bound);
  report.start_stage();
  DgmOptions paper_mumps = paper;
  paper_mumps.heat.indefinite_factorization = FactorizationKind::mumps_ldlt;
  std::vector<HeatSolveReport> mumps_solves;
  const Timing t_paper_mumps = time_dgm(paper_mumps, mumps_solves);
  int mumps_fallbacks = 0;
  for (const HeatSolveReport& s : mumps_solves) mumps_fallbacks += s.lu_fallback ? 1 : 0;
  report.stage("dgm_paper_mumps", "DGM complete, system=paper (checked MUMPS LDL')", t_paper_mumps,
               "MUMPS bound", mumps_ldlt_bound,
               fmt::format("(LU fallbacks {}/{})", mumps_fallbacks, mumps_solves.size()));
  // The default path: the size rule (heat.mumps_min_vertices) picks one of the two kinds above by
  // the vertex count, so its bound is that kind's (the timing above, not measured again).
  const FactorizationKind rule_kind = heat_factorization(paper_default.heat, g.mesh.num_vertices());
  const bool rule_mumps = rule_kind == FactorizationKind::mumps_ldlt;
  const Timing default_bound = rule_mumps ? mumps_ldlt_bound : ldlt_bound;
  report.start_stage();
  report.stage(
      "paper_default_bound",
      fmt::format("bound of the size rule's kind ({} at {} vertices; mumps_ldlt from {})",
                  to_string(rule_kind), g.mesh.num_vertices(), paper_default.heat.mumps_min_vertices),
      default_bound, "SPD bound", spd_bound);
  report.start_stage();
  std::vector<HeatSolveReport> default_solves;
  const Timing t_paper_default = time_dgm(paper_default, default_solves);
  int default_fallbacks = 0;
  for (const HeatSolveReport& s : default_solves) default_fallbacks += s.lu_fallback ? 1 : 0;
  report.stage("dgm_paper_default", "DGM complete, system=paper, default path (size rule)", t_paper_default,
               rule_mumps ? "MUMPS bound" : "LDL' bound", default_bound,
               fmt::format("({}, LU fallbacks {}/{})", to_string(rule_kind), default_fallbacks,
                           default_solves.size()));
  report.start_stage();
  const Timing lu_bound = median_seconds(repeats, [&] { umfpack_bound(indefinite, rhs); });
  report.stage("umfpack_bound", "LU bound (4 x (UMFPACK LU + 24-col solve))", lu_bound, "LDL' bound",
               ldlt_bound);
  json["dgm"] = {
      {"lu_fallbacks", fallbacks}, {"scales", paper_solves.size()}, {"max_backward_error", worst_error}};
}

// Matching (tab:pyfm-correspondence and friends) between the bench mesh and a stretched copy with
// shuffled vertex order: fit_functional_map at k = 35 (pyFM notebook weights, 24 WKS columns) +
// ZoomOut 35 → 80 against the bare 48-eigenpair eigensolve; ZoomOut 20 → 80 and its exact
// nearest-neighbour searches against the brute-force scan; fits at k = 64 and 128 (the largest the
// tables use). Spectra and descriptors are built outside the timed regions.
void bench_matching(const ShapeGeometry& g, Timing t_eig, int repeats, BenchReport& report,
                    nlohmann::json& json) {
  TriMesh stretched = g.mesh;
  stretched.V.col(0) *= 1.1;
  center_and_normalize_area(stretched);
  Rng rng(kDefaultSeed);
  const std::vector<int> order = random_permutation(stretched.num_vertices(), rng);
  std::vector<int> new_index(order.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    new_index[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  TriMesh shuffled;
  shuffled.V.resize(stretched.V.rows(), 3);
  for (std::size_t i = 0; i < order.size(); ++i)
    shuffled.V.row(static_cast<Eigen::Index>(i)) = stretched.V.row(order[i]);
  shuffled.F = stretched.F;
  for (Eigen::Index f = 0; f < shuffled.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) shuffled.F(f, c) = new_index[static_cast<std::size_t>(stretched.F(f, c))];
  const ShapeGeometry target = make_geometry(shuffled);
  const Vec& source_mass = g.mass(MassType::barycentric);
  const Vec& target_mass = target.mass(MassType::barycentric);

  SpectrumOptions basis;
  basis.count = 80;
  const Spectrum source_spectrum = compute_spectrum(g.L, source_mass, basis);
  const Spectrum target_spectrum = compute_spectrum(target.L, target_mass, basis);
  const Mat source_wks = wks(source_spectrum), target_wks = wks(target_spectrum);
  FunctionalMapOptions fit;
  fit.k_source = fit.k_target = 35;
  fit.w_descriptor = 1.0;
  fit.w_laplacian = 1e-2;
  fit.w_dcomm = 1e-1;
  ZoomOutOptions refine;
  refine.k_final = 80;
  std::vector<int> point_map;
  Mat C35;
  report.start_stage();
  const Timing t_match = median_seconds(repeats, [&] {
    C35 = fit_functional_map(source_spectrum, source_mass, source_wks, target_spectrum, target_mass,
                             target_wks, fit);
    point_map = zoomout(C35, source_spectrum, target_spectrum, target_mass, refine).point_map;
  });
  // Ground truth: target vertex i is source vertex order[i].
  std::size_t exact = 0;
  for (std::size_t i = 0; i < order.size(); ++i) exact += point_map[i] == order[i] ? 1 : 0;
  const double exact_fraction = static_cast<double>(exact) / static_cast<double>(order.size());
  report.stage("matching", "fmap fit k=35 + ZoomOut 35->80 (WKS)", t_match, "eigensolve", t_eig,
               fmt::format("(exact vertex hits {:.3f})", exact_fraction));
  json["matching"] = {{"exact_vertex_fraction", exact_fraction},
                      {"fit_k", 35},
                      {"zoomout_k_final", 80},
                      {"target", "stretched x1.1, vertex order shuffled"}};

  // ZoomOut 20 → 80 with the pruned exact search, against the same sequence with the brute-force scan.
  ZoomOutOptions from20;
  from20.k_init = 20;
  from20.k_final = 80;
  Mat refined;
  report.start_stage();
  const Timing t_zoomout = median_seconds(
      repeats, [&] { refined = zoomout(C35, source_spectrum, target_spectrum, target_mass, from20).C; });
  Mat brute;
  const Timing t_brute = median_seconds(repeats, [&] {
    brute = C35.topLeftCorner(20, 20);
    while (brute.rows() < 80) {
      const Mat embedded = source_spectrum.vectors.leftCols(brute.cols()) * brute.transpose();
      const std::vector<int> p2p =
          brute_force_nearest_rows(target_spectrum.vectors.leftCols(brute.rows()), embedded);
      const int k = static_cast<int>(brute.rows()) + 1;
      brute = fmap_from_point_map(p2p, source_spectrum, target_spectrum, target_mass, k, k);
    }
  });
  const double difference = (brute - refined).cwiseAbs().maxCoeff();
  report.stage("zoomout_20_80", "ZoomOut 20->80 (pruned exact NN)", t_zoomout, "brute-force NN", t_brute,
               fmt::format("(max |C_pruned - C_brute| = {:.1e})", difference));
  if (difference > 1e-9)
    throw NumericalError("bench: pruned and brute-force ZoomOut disagree by " + std::to_string(difference));
  for (const int k : {20, 50, 80}) {
    const Mat embedded = source_spectrum.vectors.leftCols(k) * refined.topLeftCorner(k, k).transpose();
    const Mat points = target_spectrum.vectors.leftCols(k);
    NearestRowsStats stats;
    report.start_stage();
    const Timing t_pruned = median_seconds(repeats, [&] { exact_nearest_rows(points, embedded, &stats); });
    const Timing t_scan = median_seconds(repeats, [&] { brute_force_nearest_rows(points, embedded); });
    report.stage("nearest_k" + std::to_string(k), fmt::format("exact nearest rows, k={} (pruned)", k),
                 t_pruned, "brute force", t_scan,
                 fmt::format("({} clusters, {:.3f} of the pairs scored)", stats.clusters,
                             static_cast<double>(stats.evaluated_pairs) /
                                 static_cast<double>(stats.brute_force_pairs)));
  }

  // The largest fits the tables use: k = 64 and 128 with 24 WKS columns (130-eigenpair spectra).
  SpectrumOptions wide;
  wide.count = 130;
  const Spectrum source_wide = compute_spectrum(g.L, source_mass, wide);
  const Spectrum target_wide = compute_spectrum(target.L, target_mass, wide);
  WksOptions wks24;
  wks24.num_energies = 24;
  const Mat source_wks24 = wks(source_wide, wks24), target_wks24 = wks(target_wide, wks24);
  for (const int k : {64, 128}) {
    FunctionalMapOptions large = fit;
    large.k_source = large.k_target = k;
    FunctionalMapFitSummary summary;
    report.start_stage();
    const Timing seconds = median_seconds(repeats, [&] {
      fit_functional_map(source_wide, source_mass, source_wks24, target_wide, target_mass, target_wks24,
                         large, &summary);
    });
    report.stage("fmap_fit_k" + std::to_string(k), fmt::format("fmap fit k={} (24 WKS columns)", k), seconds,
                 "eigensolve", t_eig, fmt::format("({} iterations)", summary.iterations));
  }
}

bool wanted(const std::set<std::string>& stages, const std::string& group) {
  return stages.empty() || stages.count(group) > 0;
}

}  // namespace

int bench_command(const GlobalOptions& /*global: threads and quiet are set process-wide*/,
                  const BenchOptions& options) {
  const std::set<std::string> known = {"operators", "dgm", "spectral", "matching", "extended"};
  const std::set<std::string> stages(options.stages.begin(), options.stages.end());
  for (const std::string& s : stages)
    if (known.count(s) == 0)
      throw InvalidInputError("bench --stages: unknown stage group '" + s +
                              "' (expected operators, dgm, spectral, matching, extended)");
  if (options.subdivide < 0 || options.subdivide > 4)
    throw InvalidInputError("bench --subdivide " + std::to_string(options.subdivide) + ": expected 0..4");
  TriMesh mesh;
  std::string source;
  if (!options.mesh.empty()) {
    mesh = load_mesh(options.mesh);
    source = options.mesh;
  } else {
    // FAUST's vertex count, on the synthetic humanoid (the paper's tab:efficiency reference).
    mesh = synthetic_benchmark_mesh(6890);
    source = "synthetic humanoid template";
  }
  if (options.subdivide > 0) {
    mesh = loop_subdivide(mesh, options.subdivide);
    source += fmt::format(", {} round(s) of Loop subdivision", options.subdivide);
  }
  center_and_normalize_area(mesh);
  const int repeats = std::max(1, options.repeats);
  nlohmann::json report_json = {{"mesh", source},
                                {"vertices", mesh.num_vertices()},
                                {"faces", mesh.num_faces()},
                                {"repeats", repeats},
                                {"threads", thread_count()}};
  std::cout << fmt::format("bench: {} ({} vertices, {} faces), median of {} runs, {} threads\n", source,
                           mesh.num_vertices(), mesh.num_faces(), repeats, thread_count());
  BenchReport report(report_json);

  ShapeGeometry g;
  report.start_stage();
  const Timing t_operators = median_seconds(repeats, [&] { g = make_geometry(mesh); });
  if (wanted(stages, "operators"))
    report.stage("operators", "operators (cotan L, lumped M, edge graph)", t_operators);

  if (wanted(stages, "dgm")) bench_dgm(g, repeats, report, report_json);

  SpectrumOptions spectrum_options;
  Timing t_eig;
  if (wanted(stages, "spectral") || wanted(stages, "matching")) {
    report.start_stage();
    t_eig = median_seconds(repeats, [&] {
      const Spectrum s = compute_spectrum(g.L, g.mass(MassType::barycentric), spectrum_options);
      if (s.values.size() != spectrum_options.count) throw std::logic_error("bad spectrum");
    });
    report.stage("eigensolve", "bare eigensolve (48 eigenpairs)", t_eig);
  }
  if (wanted(stages, "spectral")) {
    const std::vector<std::pair<std::string, std::function<Mat(const Spectrum&)>>> signatures = {
        {"HKS", [](const Spectrum& s) { return hks(s); }},
        {"WKS", [](const Spectrum& s) { return wks(s); }},
        {"SI-HKS", [](const Spectrum& s) { return sihks(s); }}};
    for (const auto& [name, signature] : signatures) {
      report.start_stage();
      const Timing t_full = median_seconds(repeats, [&] {
        const Spectrum s = compute_spectrum(g.L, g.mass(MassType::barycentric), spectrum_options);
        const Mat d = signature(s);
        if (d.rows() != g.mesh.num_vertices()) throw std::logic_error("bad signature");
      });
      std::string stage_name = name;
      std::transform(stage_name.begin(), stage_name.end(), stage_name.begin(),
                     [](char c) { return c == '-' ? '_' : static_cast<char>(std::tolower(c)); });
      report.stage(stage_name, name + " (spectrum + signature)", t_full, "eigensolve", t_eig);
    }
  }
  if (wanted(stages, "matching")) bench_matching(g, t_eig, repeats, report, report_json);

  if (wanted(stages, "extended")) {
    // Every tab:extended-timing method exactly as the tables configure it, against the eigen-based
    // HKS (spectrum + signature) of the same descriptors.yaml, from the built operators.
    const std::filesystem::path library_path = default_experiments_dir() / "descriptors.yaml";
    const ConfigNode library = ConfigNode::load_file(library_path);
    const auto time_named = [&](const std::string& name) {
      const DescriptorSpec spec = parse_descriptor_spec(library[name]);
      report.start_stage();
      return median_seconds(repeats, [&] {
        const Mat d = compute_local_descriptor(g, spec, nullptr);
        if (d.rows() != g.mesh.num_vertices()) throw std::logic_error("bad descriptor " + name);
      });
    };
    const Timing t_hks = time_named("hks");
    report.stage("configured_hks", "HKS as configured (descriptors.yaml: hks)", t_hks);
    for (const auto& [label, name] :
         std::vector<std::pair<std::string, std::string>>{{"DGM", "dgm"},
                                                          {"GMSD-HKS", "gmsd_hks"},
                                                          {"GMSD-WKS", "gmsd_wks"},
                                                          {"HKS-Cheb", "hks_cheb"},
                                                          {"HKS-Pade", "hks_pade"},
                                                          {"HKS-MR proxy", "hks_mr"}}) {
      const Timing seconds = time_named(name);
      report.stage("configured_" + name, label + " (descriptors.yaml: " + name + ")", seconds, "HKS", t_hks);
    }
    report_json["descriptor_library"] = library_path.string();
  }
  report.print_machine_lines();
  report_json["environment"] = environment_report();
  if (!options.json.empty()) write_file_atomic(options.json, report_json.dump(2));
  return 0;
}

}  // namespace pr::cli
