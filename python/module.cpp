// The Python module `paper_repro`: the library's descriptors, operators, functional maps and
// retrieval for NumPy arrays, built from the same code as the command-line program (docs/python.md).
//
// Arrays: V is (#V, 3) float64, F is (#F, 3) integer; results are float64 NumPy arrays that own
// the library's matrices (returned without a copy, Fortran order). Options are keyword arguments
// with the names of the YAML configs, deep-merged over experiments/descriptors.yaml exactly as a
// config's `with:` block and as `paper_repro describe --set`; library errors are raised as the
// exceptions below with the library's one-line messages.
#include <dlfcn.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "aggregate/encoding.h"
#include "core/errors.h"
#include "core/library_log.h"
#include "core/log.h"
#include "core/parallel.h"
#include "correspondence_common.h"
#include "data/prepare.h"
#include "matching/functional_map.h"
#include "matching/zoomout.h"
#include "mesh/io.h"
#include "operators/laplacian.h"
#include "operators/spectrum.h"
#include "repro/build_info.h"
#include "repro/config.h"
#include "repro/protocols.h"
#include "repro/registry.h"
#include "retrieval/metrics.h"
#include "standalone.h"

namespace py = pybind11;

namespace {

using RowMatrix3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using RowMatrix3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using ConstRowMatrix3d = Eigen::Ref<const RowMatrix3d>;  // a C-order (n, 3) float64 array maps without a copy
using ConstRowMatrix3i = Eigen::Ref<const RowMatrix3i>;

// OpenBLAS runs on one thread inside a library call, as in the CLI (pr::limit_blas_threads), so that
// results equal the CLI's bit for bit; the caller's setting is restored afterwards.
class SingleThreadedBlas {
 public:
  SingleThreadedBlas() {
    get_ = reinterpret_cast<int (*)()>(::dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    set_ = reinterpret_cast<void (*)(int)>(::dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    if (get_ && set_) {
      previous_ = get_();
      set_(1);
    }
  }
  ~SingleThreadedBlas() {
    if (get_ && set_) set_(previous_);
  }
  SingleThreadedBlas(const SingleThreadedBlas&) = delete;
  SingleThreadedBlas& operator=(const SingleThreadedBlas&) = delete;

 private:
  int (*get_)() = nullptr;
  void (*set_)(int) = nullptr;
  int previous_ = 1;
};

// Releases the GIL and pins BLAS for the duration of a computation.
struct Computing {
  SingleThreadedBlas blas;
  py::gil_scoped_release release;
};

std::filesystem::path experiments_dir() { return pr::default_experiments_dir(); }

pr::TriMesh to_mesh(const ConstRowMatrix3d& V, const ConstRowMatrix3i& F) {
  pr::TriMesh mesh;
  mesh.V = V;  // the library's mesh type is column-major: one copy of the coordinates
  mesh.F = F;
  return mesh;
}

// The same validation (and, with normalize, centring and unit area) as describe / data import.
pr::PreparedMesh prepare(const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, const std::string& what,
                         bool normalize) {
  return pr::prepare_mesh(to_mesh(V, F), what, normalize);
}

// Operators act on the mesh exactly as given, which must then need no clean-up.
pr::TriMesh checked_as_given(const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, const std::string& what) {
  pr::TriMesh mesh = to_mesh(V, F);
  pr::TriMesh copy = mesh;
  const pr::ValidationReport report = pr::validate_mesh(copy, what);
  if (copy.num_vertices() != mesh.num_vertices())
    throw pr::InvalidInputError(what + ": validation would remove " +
                                std::to_string(mesh.num_vertices() - copy.num_vertices()) + " vertices (" +
                                (report.warnings.empty() ? std::string() : report.warnings.front()) +
                                "); pass the output of paper_repro.prepare_mesh(V, F, normalize=False)");
  return mesh;
}

pr::MassType mass_type(const std::string& name) {
  if (name == "barycentric") return pr::MassType::barycentric;
  if (name == "voronoi") return pr::MassType::voronoi;
  throw pr::InvalidInputError("mass '" + name + "': expected barycentric or voronoi");
}

// Python values → JSON, for options that go through the YAML parsers.
nlohmann::json to_json(const py::handle& value) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) return value.cast<long long>();
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::dict>(value)) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& [key, item] : value.cast<py::dict>())
      object[py::str(key).cast<std::string>()] = to_json(item);
    return object;
  }
  if (py::isinstance<py::array>(value) || py::isinstance<py::list>(value) ||
      py::isinstance<py::tuple>(value)) {
    const py::object items =
        py::isinstance<py::array>(value) ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
    if (py::isinstance<py::array>(value) && !py::isinstance<py::list>(items))
      return to_json(items);  // 0-d array
    nlohmann::json array = nlohmann::json::array();
    for (const auto& item : items) array.push_back(to_json(item));
    return array;
  }
  if (py::hasattr(value, "item")) return to_json(value.attr("item")());  // NumPy scalars
  throw pr::InvalidInputError("option value " + py::repr(value).cast<std::string>() +
                              ": expected a number, bool, string, list or dict");
}

// Keyword options → nested overrides; "a.b" and "a__b" both name the nested key b of a.
nlohmann::json overrides_from_kwargs(const py::kwargs& kwargs) {
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [key, value] : kwargs) {
    std::string name = py::str(key).cast<std::string>();
    for (std::size_t at; (at = name.find("__")) != std::string::npos;) name.replace(at, 2, ".");
    pr::experiments::add_override(overrides, name, to_json(value));
  }
  return overrides;
}

py::object from_json(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

pr::DescriptorSpec resolve(const std::string& name, const nlohmann::json& overrides) {
  return pr::resolve_descriptor(pr::experiments::descriptor_library_file(experiments_dir()), name, overrides,
                                "keyword options");
}

pr::Mat describe(const std::string& name, const ConstRowMatrix3d& V, const ConstRowMatrix3i& F,
                 bool prepare_mesh, const py::kwargs& kwargs) {
  const pr::DescriptorSpec spec = resolve(name, overrides_from_kwargs(kwargs));
  const std::string what = "paper_repro." + name + "(V, F)";
  pr::PreparedMesh mesh = prepare(V, F, what, prepare_mesh);
  Computing computing;
  return pr::experiments::describe_prepared_mesh(mesh, spec, nullptr, what);
}

// A spectrum from arrays (the library type owns its matrices).
pr::Spectrum make_spectrum(const Eigen::Ref<const pr::Vec>& values, const Eigen::Ref<const pr::Mat>& vectors,
                           const char* which) {
  if (values.size() != vectors.cols())
    throw pr::InvalidInputError(std::string(which) + ": " + std::to_string(values.size()) +
                                " eigenvalues but " + std::to_string(vectors.cols()) +
                                " eigenvector columns");
  pr::Spectrum spectrum;
  spectrum.values = values;
  spectrum.vectors = vectors;
  return spectrum;
}

pr::Spectrum basis_only(const Eigen::Ref<const pr::Mat>& vectors) {
  pr::Spectrum spectrum;
  spectrum.vectors = vectors;
  spectrum.values = pr::Vec::Zero(vectors.cols());  // ZoomOut and the point map use the vectors only
  return spectrum;
}

// `aggregation:` block keys (parse_aggregation) from keyword options.
pr::AggregationProtocol aggregation_from_kwargs(const py::kwargs& kwargs) {
  const nlohmann::json options = overrides_from_kwargs(kwargs);
  return pr::parse_aggregation(pr::ConfigNode::parse(options.dump(), "paper_repro.vlad_fit keyword options"));
}

std::vector<pr::Mat> to_mats(const std::vector<Eigen::Ref<const pr::Mat>>& arrays) {
  return std::vector<pr::Mat>(arrays.begin(), arrays.end());
}

py::object scipy_csr(const pr::SparseMatrix& matrix) {
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> csr = matrix;
  csr.makeCompressed();
  const auto nnz = csr.nonZeros();
  py::array_t<double> data(nnz);
  py::array_t<int> indices(nnz), indptr(csr.rows() + 1);
  std::copy(csr.valuePtr(), csr.valuePtr() + nnz, data.mutable_data());
  std::copy(csr.innerIndexPtr(), csr.innerIndexPtr() + nnz, indices.mutable_data());
  std::copy(csr.outerIndexPtr(), csr.outerIndexPtr() + csr.rows() + 1, indptr.mutable_data());
  return py::module_::import("scipy.sparse")
      .attr("csr_matrix")(py::make_tuple(data, indices, indptr), py::make_tuple(csr.rows(), csr.cols()));
}

}  // namespace

PYBIND11_MODULE(paper_repro, m) {
  m.doc() =
      "Descriptors (DGM, HKS, WKS, SI-HKS, GMSD, heat approximations), Laplacians, spectra, functional maps "
      "with ZoomOut, VLAD and retrieval from the paper_repro C++ library. See docs/python.md in the source "
      "tree.";
  m.attr("__version__") = pr::build_info::kVersion;
  pr::init_library_logging();
  pr::set_quiet(true);  // no progress lines in notebooks; paper_repro.set_quiet(False) shows them

  // Exceptions: the library's types, with its messages. Base classes first: pybind11 tries the
  // translators in reverse order, so the derived ones must come later.
  static py::exception<pr::InvalidInputError> invalid_input(m, "InvalidInputError", PyExc_ValueError);
  static py::exception<pr::MeshError> mesh_error(m, "MeshError", invalid_input.ptr());
  static py::exception<pr::ConfigError> config_error(m, "ConfigError", invalid_input.ptr());
  static py::exception<pr::UnknownNameError> unknown_name(m, "UnknownNameError", invalid_input.ptr());
  static py::exception<pr::DatasetError> dataset_error(m, "DatasetError", PyExc_RuntimeError);
  static py::exception<pr::NumericalError> numerical_error(m, "NumericalError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const pr::MeshError& e) {
      mesh_error(e.what());
    } catch (const pr::ConfigError& e) {
      config_error(e.what());
    } catch (const pr::UnknownNameError& e) {
      unknown_name(e.what());
    } catch (const pr::InvalidInputError& e) {
      invalid_input(e.what());
    } catch (const pr::DatasetError& e) {
      dataset_error(e.what());
    } catch (const pr::NumericalError& e) {
      numerical_error(e.what());
    }
  });

  m.def("set_quiet", &pr::set_quiet, py::arg("quiet") = true,
        "Progress lines and warnings on stderr off (the default in Python) or on.");
  m.def("set_threads", &pr::set_thread_count, py::arg("threads") = 0,
        "Worker threads of the library (0 = all cores); results do not depend on it.");
  m.def(
      "library_log",
      [] {
        py::list out;
        for (const pr::LibraryLogEntry& e : pr::library_log())
          out.append(py::dict(py::arg("severity") = e.severity, py::arg("where") = e.where,
                              py::arg("message") = e.message, py::arg("count") = e.count));
        return out;
      },
      "Messages Ceres logged through glog in this process (counted, never printed).");

  // --- meshes ---
  m.def(
      "read_mesh",
      [](const std::string& path) {
        const pr::TriMesh mesh = pr::read_mesh(path);
        return py::make_tuple(RowMatrix3d(mesh.V), RowMatrix3i(mesh.F));
      },
      py::arg("path"), "OFF/PLY/OBJ file → (V (#V,3) float64, F (#F,3) int32), as written (not validated).");
  m.def(
      "prepare_mesh",
      [](const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, bool normalize) {
        const pr::PreparedMesh mesh = prepare(V, F, "paper_repro.prepare_mesh(V, F)", normalize);
        return py::make_tuple(
            RowMatrix3d(mesh.mesh.V), RowMatrix3i(mesh.mesh.F),
            py::array_t<int>(static_cast<py::ssize_t>(mesh.raw_index.size()), mesh.raw_index.data()));
      },
      py::arg("V"), py::arg("F"), py::arg("normalize") = true,
      "What describe, match and the descriptor functions compute on: validated (largest component kept), "
      "then, with normalize, centred and scaled to unit area. Returns (V, F, kept): kept[i] = input vertex "
      "of vertex i.");

  // --- descriptors ---
  const char* descriptor_doc =
      "Per-vertex descriptor (#V, d) float64 with experiments/descriptors.yaml's settings for this entry, "
      "overridden by keyword options with the YAML's names (nested as dicts, or 'a__b' / 'a.b'), e.g. "
      "heat={'system': 'as_written'} or seeds__count=32. prepare=True validates, centres and scales to unit "
      "area as `paper_repro describe` does (prepare=False: validated only); rows follow the input vertices, "
      "NaN rows for vertices validation removed.";
  m.def(
      "descriptor",
      [](const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, const std::string& name, bool prepare_mesh,
         const py::kwargs& kwargs) { return describe(name, V, F, prepare_mesh, kwargs); },
      py::arg("V"), py::arg("F"), py::arg("name"), py::kw_only(), py::arg("prepare") = true, descriptor_doc);
  for (const char* name :
       {"dgm", "hks", "wks", "sihks", "gmsd_hks", "gmsd_wks", "hks_cheb", "hks_pade", "hks_mr"}) {
    const std::string entry = name;
    m.def(
        name,
        [entry](const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, bool prepare_mesh,
                const py::kwargs& kwargs) { return describe(entry, V, F, prepare_mesh, kwargs); },
        py::arg("V"), py::arg("F"), py::kw_only(), py::arg("prepare") = true, descriptor_doc);
  }
  m.def(
      "descriptor_settings",
      [](const std::string& name, const py::kwargs& kwargs) {
        return from_json(resolve(name, overrides_from_kwargs(kwargs)).to_json());
      },
      py::arg("name"),
      "The resolved settings (every default filled in) a descriptor call with these options uses.");
  m.def(
      "descriptor_names",
      [] {
        return pr::ConfigNode::load_file(pr::experiments::descriptor_library_file(experiments_dir())).keys();
      },
      "The entries of experiments/descriptors.yaml.");

  // --- operators (on the mesh as given) ---
  m.def(
      "laplacian",
      [](const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, const std::string& mass,
         bool scipy) -> py::object {
        const pr::TriMesh mesh = checked_as_given(V, F, "paper_repro.laplacian(V, F)");
        pr::SparseMatrix L;
        pr::Vec M;
        {
          Computing computing;
          L = pr::cotan_stiffness(mesh);
          M = pr::lumped_mass(mesh, mass_type(mass));
        }
        if (!scipy) {
          Eigen::SparseMatrix<double, Eigen::RowMajor, int> csr = L;
          csr.makeCompressed();
          const auto nnz = csr.nonZeros();
          return py::make_tuple(py::make_tuple(py::array_t<double>(nnz, csr.valuePtr()),
                                               py::array_t<int>(nnz, csr.innerIndexPtr()),
                                               py::array_t<int>(csr.rows() + 1, csr.outerIndexPtr()),
                                               py::make_tuple(csr.rows(), csr.cols())),
                                M);
        }
        const py::object diags = py::module_::import("scipy.sparse").attr("diags");
        return py::make_tuple(scipy_csr(L), diags(M).attr("tocsr")());
      },
      py::arg("V"), py::arg("F"), py::kw_only(), py::arg("mass") = "barycentric", py::arg("scipy") = true,
      "(L, M): L the PSD cotangent stiffness (rows sum to 0; libigl's cotmatrix is -L), M the lumped mass "
      "(barycentric or voronoi), as scipy.sparse CSR matrices; scipy=False: ((data, indices, indptr, "
      "shape), mass diagonal). The generalised eigenproblem is L phi = lambda M phi.");
  m.def(
      "mass",
      [](const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, const std::string& kind) {
        return pr::lumped_mass(checked_as_given(V, F, "paper_repro.mass(V, F)"), mass_type(kind));
      },
      py::arg("V"), py::arg("F"), py::arg("kind") = "barycentric",
      "Diagonal of the lumped mass matrix (#V,).");
  m.def(
      "spectrum",
      [](const ConstRowMatrix3d& V, const ConstRowMatrix3i& F, int k, double shift, const std::string& mass) {
        const pr::TriMesh mesh = checked_as_given(V, F, "paper_repro.spectrum(V, F)");
        pr::SpectrumOptions options;
        options.count = k;
        options.shift = shift;
        pr::Spectrum spectrum;
        {
          Computing computing;
          spectrum = pr::compute_spectrum(pr::cotan_stiffness(mesh), pr::lumped_mass(mesh, mass_type(mass)),
                                          options);
        }
        return py::make_tuple(std::move(spectrum.values), std::move(spectrum.vectors));
      },
      py::arg("V"), py::arg("F"), py::arg("k") = 48, py::kw_only(), py::arg("shift") = -0.01,
      py::arg("mass") = "barycentric",
      "(evals (k,), evecs (#V, k)): smallest eigenpairs of L phi = lambda M phi, ascending, M-orthonormal, "
      "each vector's largest-magnitude entry positive (shift-invert Lanczos at sigma = shift, as pyFM's "
      "eigsh).");

  // --- functional maps ---
  m.def(
      "functional_map",
      [](const Eigen::Ref<const pr::Vec>& evals_source, const Eigen::Ref<const pr::Mat>& evecs_source,
         const Eigen::Ref<const pr::Vec>& mass_source, const Eigen::Ref<const pr::Mat>& descr_source,
         const Eigen::Ref<const pr::Vec>& evals_target, const Eigen::Ref<const pr::Mat>& evecs_target,
         const Eigen::Ref<const pr::Vec>& mass_target, const Eigen::Ref<const pr::Mat>& descr_target,
         bool summary, const py::kwargs& kwargs) -> py::object {
        // Defaults and validation: the `matching.fit` block of tab_pyfm_correspondence.yaml.
        const pr::ConfigNode config =
            pr::ConfigNode::load_file(experiments_dir() / "tab_pyfm_correspondence.yaml");
        nlohmann::json matching = config["matching"].to_json();
        for (const auto& [key, value] : kwargs)
          matching["fit"][py::str(key).cast<std::string>()] = to_json(value);
        // The basis size is the caller's choice; the spectrum count there only bounds the config's own runs.
        matching["spectrum"]["count"] = 100000;
        const pr::experiments::FmapProtocol protocol = pr::experiments::read_fmap_protocol(
            pr::ConfigNode::parse(matching.dump(), "paper_repro.functional_map keyword options"),
            config["evaluation"]);
        const pr::Spectrum source = make_spectrum(evals_source, evecs_source, "source");
        const pr::Spectrum target = make_spectrum(evals_target, evecs_target, "target");
        pr::FunctionalMapFitSummary fit;
        pr::Mat C;
        {
          Computing computing;
          C = pr::fit_functional_map(source, mass_source, descr_source, target, mass_target, descr_target,
                                     protocol.fit, &fit);
        }
        if (!summary) return py::cast(std::move(C));
        return py::make_tuple(
            std::move(C),
            py::dict(py::arg("initial_energy") = fit.initial_energy,
                     py::arg("final_energy") = fit.final_energy, py::arg("iterations") = fit.iterations,
                     py::arg("converged") = fit.converged, py::arg("message") = fit.message));
      },
      py::arg("evals_source"), py::arg("evecs_source"), py::arg("mass_source"), py::arg("descr_source"),
      py::arg("evals_target"), py::arg("evecs_target"), py::arg("mass_target"), py::arg("descr_target"),
      py::kw_only(), py::arg("summary") = false,
      "pyFM's functional-map fit (Ceres L-BFGS): C (k x k) maps source spectral coefficients to the "
      "target's. Keyword options: the `matching.fit` keys of experiments/tab_pyfm_correspondence.yaml "
      "(k=35, w_descriptor=1, w_laplacian=0.01, w_dcomm=0.1, w_orient=0, descriptor_subsample=1, "
      "normalize_descriptors=True, init='zeros'). summary=True also returns the solver summary.");
  m.def(
      "point_map",
      [](const Eigen::Ref<const pr::Mat>& C, const Eigen::Ref<const pr::Mat>& evecs_source,
         const Eigen::Ref<const pr::Mat>& evecs_target) {
        const pr::Spectrum source = basis_only(evecs_source), target = basis_only(evecs_target);
        Computing computing;
        const std::vector<int> p2p = pr::point_map_from_fmap(C, source, target);
        return Eigen::VectorXi(
            Eigen::Map<const Eigen::VectorXi>(p2p.data(), static_cast<Eigen::Index>(p2p.size())));
      },
      py::arg("C"), py::arg("evecs_source"), py::arg("evecs_target"),
      "pyFM FM_to_p2p: for each TARGET vertex the nearest source vertex in the spectral embedding (p2p_21).");
  m.def(
      "zoomout",
      [](const Eigen::Ref<const pr::Mat>& C, const Eigen::Ref<const pr::Mat>& evecs_source,
         const Eigen::Ref<const pr::Mat>& evecs_target, const Eigen::Ref<const pr::Vec>& mass_target,
         int k_final, int step, int k_init) {
        const pr::Spectrum source = basis_only(evecs_source), target = basis_only(evecs_target);
        pr::ZoomOutOptions options;
        options.k_final = k_final;
        options.step = step;
        options.k_init = k_init;
        pr::ZoomOutResult result;
        {
          Computing computing;
          result = pr::zoomout(C, source, target, mass_target, options);
        }
        return py::make_tuple(std::move(result.C), Eigen::VectorXi(Eigen::Map<const Eigen::VectorXi>(
                                                       result.point_map.data(),
                                                       static_cast<Eigen::Index>(result.point_map.size()))));
      },
      py::arg("C"), py::arg("evecs_source"), py::arg("evecs_target"), py::arg("mass_target"), py::kw_only(),
      py::arg("k_final") = 80, py::arg("step") = 1, py::arg("k_init") = 0,
      "ZoomOut (pyFM zoomout_refine): (C (k_final x k_final), p2p (#V_target,) target -> source vertex).");
  m.def(
      "match",
      [](const ConstRowMatrix3d& V_source, const ConstRowMatrix3i& F_source, const ConstRowMatrix3d& V_target,
         const ConstRowMatrix3i& F_target, const std::string& descriptor, std::optional<int> k,
         std::optional<int> zoomout, std::optional<std::vector<int>> ground_truth, std::optional<int> samples,
         const py::kwargs& kwargs) {
        pr::experiments::MatchRequest request;
        request.descriptor = descriptor;
        request.overrides = overrides_from_kwargs(kwargs);
        request.k = k;
        request.zoomout_final = zoomout;
        request.samples = samples;
        const pr::experiments::MatchSettings settings =
            pr::experiments::match_settings(experiments_dir(), request);
        const pr::PreparedMesh source = prepare(V_source, F_source, "paper_repro.match source", true);
        const pr::PreparedMesh target = prepare(V_target, F_target, "paper_repro.match target", true);
        pr::experiments::MatchResult result;
        {
          Computing computing;
          result = pr::experiments::match_prepared_meshes(source, target, settings,
                                                          ground_truth ? &*ground_truth : nullptr, nullptr);
        }
        py::dict out;
        out["target_to_source"] = Eigen::VectorXi(Eigen::Map<const Eigen::VectorXi>(
            result.target_to_source.data(), static_cast<Eigen::Index>(result.target_to_source.size())));
        out["fit"] = py::dict(
            py::arg("iterations") = result.fit.iterations, py::arg("converged") = result.fit.converged,
            py::arg("final_energy") = result.fit.final_energy, py::arg("message") = result.fit.message);
        out["seconds"] = result.fit_zoomout_seconds;
        if (result.quality)
          out["quality"] =
              py::dict(py::arg("mean_geodesic_error") = result.quality->mean_geodesic_error,
                       py::arg("hit_at_10_percent") = result.quality->hit_rate,
                       py::arg("nn_mean_geodesic_error") = result.quality->nn_mean_geodesic_error,
                       py::arg("nn_hit_at_10_percent") = result.quality->nn_hit_rate,
                       py::arg("evaluated") = result.quality->evaluated);
        out["settings"] =
            from_json(nlohmann::json{{"descriptor", settings.descriptor.to_json()},
                                     {"protocol", pr::experiments::to_json(settings.protocol)}});
        return out;
      },
      py::arg("V_source"), py::arg("F_source"), py::arg("V_target"), py::arg("F_target"), py::kw_only(),
      py::arg("descriptor") = "wks", py::arg("k") = py::none(), py::arg("zoomout") = py::none(),
      py::arg("ground_truth") = py::none(), py::arg("samples") = py::none(),
      "`paper_repro match` on arrays: both meshes prepared as by describe, descriptor (keyword options as "
      "for descriptor()), functional map at k (35) and ZoomOut to `zoomout` (80). Returns a dict with "
      "target_to_source (per TARGET input vertex its source input vertex, -1 where validation removed it) "
      "and, given ground_truth (per target vertex the source vertex, -1 = none), the mean geodesic error "
      "and hit@10%.");

  // --- aggregation and retrieval ---
  py::class_<pr::FittedEncoder>(m, "Encoder", "A fitted VLAD/pooling encoder (codebook and optional PCA).")
      .def_property_readonly("centroids",
                             [](const pr::FittedEncoder& e) -> py::object {
                               if (!e.codebook) return py::none();
                               return py::cast(e.codebook->centroids);
                             })
      .def_property_readonly("pca_components",
                             [](const pr::FittedEncoder& e) -> py::object {
                               if (!e.pca) return py::none();
                               return py::cast(e.pca->components);
                             })
      .def_property_readonly("settings",
                             [](const pr::FittedEncoder& e) { return from_json(pr::to_json(e.protocol)); })
      .def(
          "encode",
          [](const pr::FittedEncoder& e, const std::vector<Eigen::Ref<const pr::Mat>>& descriptors) {
            const std::vector<pr::Mat> locals = to_mats(descriptors);
            Computing computing;
            return e.encode(locals);
          },
          py::arg("descriptors"), "Global codes, one row per shape.");
  m.def(
      "vlad_fit",
      [](const std::vector<Eigen::Ref<const pr::Mat>>& descriptors, std::optional<std::vector<int>> fit,
         const py::kwargs& kwargs) {
        const pr::AggregationProtocol protocol = aggregation_from_kwargs(kwargs);
        const std::vector<pr::Mat> locals = to_mats(descriptors);
        Computing computing;
        return pr::fit_encoder(locals, fit.value_or(std::vector<int>{}), protocol);
      },
      py::arg("descriptors"), py::kw_only(), py::arg("fit") = py::none(),
      "Fits the codebook (k-means++) on sampled vertices of the `fit` shapes (all if None), then the PCA. "
      "Keyword options: a table config's `aggregation:` keys (kind='vlad', clusters=16, seed=13, "
      "max_iterations=100, restarts=1, samples_per_shape=1000, sample_seed=13, "
      "normalization=['signed_sqrt','intra_l2','l2'], pca_dimensions=0, pca_whiten=False; the fair "
      "protocol uses pca_dimensions=96).");
  m.def(
      "vlad_encode",
      [](const pr::FittedEncoder& encoder, const std::vector<Eigen::Ref<const pr::Mat>>& descriptors) {
        const std::vector<pr::Mat> locals = to_mats(descriptors);
        Computing computing;
        return encoder.encode(locals);
      },
      py::arg("encoder"), py::arg("descriptors"),
      "Global codes of shapes under a fitted encoder (rows = shapes).");
  m.def(
      "retrieval_scores",
      [](const py::object& codes, const py::sequence& labels, const py::object& distances) {
        // Classes by Python equality and hash, as dict keys: 1, 1.0 and numpy.int64(1) are one class.
        py::dict ids;
        std::vector<int> label_ids;
        for (const auto& label : labels) {
          if (!ids.contains(label)) ids[label] = py::int_(ids.size());
          label_ids.push_back(ids[label].cast<int>());
        }
        pr::Mat D;
        if (!distances.is_none()) {
          D = distances.cast<pr::Mat>();
        } else {
          if (codes.is_none()) throw pr::InvalidInputError("retrieval_scores: give codes or distances");
          const pr::Mat X = codes.cast<pr::Mat>();
          D = pr::cosine_distance_matrix(X);
        }
        if (D.rows() != D.cols() || D.rows() != static_cast<Eigen::Index>(label_ids.size()))
          throw pr::InvalidInputError("retrieval_scores: " + std::to_string(label_ids.size()) +
                                      " labels for a " + std::to_string(D.rows()) + "x" +
                                      std::to_string(D.cols()) + " distance matrix");
        const pr::RetrievalScores scores = pr::evaluate_retrieval(D, label_ids);
        return py::dict(py::arg("map") = scores.map, py::arg("top1") = scores.top1,
                        py::arg("average_precision") = scores.average_precision);
      },
      py::arg("codes"), py::arg("labels"), py::kw_only(), py::arg("distances") = py::none(),
      "Leave-one-out retrieval by cosine distance of the codes (or a given distance matrix): mAP, top-1 "
      "and the per-query average precision (NaN for a query alone in its class), as the tables compute "
      "them.");
}
