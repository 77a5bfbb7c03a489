// The two views of the synthetic benchmark (synth_faust_reg, synth_tosca): shapes generated from
// the class templates, written with their manifests, ground truth and side labels into a staging
// folder that is renamed into place once complete; and the bench's single humanoid mesh.
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "core/errors.h"
#include "core/fs.h"
#include "core/log.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/rng.h"
#include "core/sha256.h"
#include "data/manifest.h"
#include "data/synthetic/internal.h"
#include "mesh/geometry.h"
#include "mesh/io.h"

namespace pr {
namespace synthetic_detail {

// TOSCA-like uneven class sizes (weights of the classes above, in order; TOSCA itself has
// michael 20, victoria 12, david 7, cat 11, dog 9, wolf 3, horse 8, centaur 6, gorilla 4).
const std::array<double, 11> kClassWeights = {16, 10, 7, 10, 8, 4, 7, 5, 4, 5, 4};

// ---------------------------------------------------------------------------------------------
// Views
// ---------------------------------------------------------------------------------------------

std::string options_hash(const std::string& view, const SyntheticOptions& o) {
  Sha256 h;
  h.update(kGeneratorVersion).update(view);
  h.update_u64(o.seed).update_f64(target_edge(o));
  h.update_u64(static_cast<std::uint64_t>(o.faust_subjects))
      .update_u64(static_cast<std::uint64_t>(o.faust_poses));
  h.update_u64(static_cast<std::uint64_t>(o.tosca_shapes));
  h.update_f64(o.subject_variation).update_f64(o.pose_variation).update_f64(o.pose_subject_jitter);
  h.update_f64(o.noise_fraction).update_f64(o.tosca_edge_jitter);
  h.update_f64(o.shape_nuisance).update_f64(o.tosca_shape_variation).update_f64(o.tosca_variant_variation);
  h.update_u64(o.write_posed_templates ? 1 : 0);
  return h.hex_digest();
}

std::string generator_string(const SyntheticOptions& o) {
  std::ostringstream out;
  out.precision(17);
  out << kGeneratorVersion << " seed=" << o.seed << " target_edge_length=" << target_edge(o)
      << " faust_subjects=" << o.faust_subjects << " faust_poses=" << o.faust_poses
      << " tosca_shapes=" << o.tosca_shapes << " subject_variation=" << o.subject_variation
      << " pose_variation=" << o.pose_variation << " pose_subject_jitter=" << o.pose_subject_jitter
      << " noise_fraction=" << o.noise_fraction << " tosca_edge_jitter=" << o.tosca_edge_jitter
      << " shape_nuisance=" << o.shape_nuisance << " tosca_shape_variation=" << o.tosca_shape_variation
      << " tosca_variant_variation=" << o.tosca_variant_variation;
  return out.str();
}

std::string format_number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string two_digits(int i) {
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "%02d", i);
  return buffer;
}

// Deterministic stream identifiers (Rng::split), one family per kind of random choice.
constexpr std::uint64_t kStreamFaustSubject = 1ull << 20;
constexpr std::uint64_t kStreamFaustPose = 2ull << 20;
constexpr std::uint64_t kStreamFaustShape = 3ull << 20;
constexpr std::uint64_t kStreamToscaShape = 4ull << 20;
constexpr std::uint64_t kStreamMesher = 5ull << 20;

std::uint64_t mesher_seed(const SyntheticOptions& options, std::size_t class_index) {
  return Rng(options.seed).split(kStreamMesher + class_index).next_u64() & 0x7fffffffu;
}

struct WrittenShape {
  ShapeEntry entry;
  double distortion = 0;
};

ShapeEntry write_shape(const std::filesystem::path& folder, const std::string& id, const std::string& label,
                       TriMesh mesh, const std::vector<int>& correspondence, const std::vector<int>& side) {
  center_and_normalize_area(mesh);
  require_valid(mesh, id);
  ShapeEntry entry;
  entry.id = id;
  entry.file = "meshes/" + id + ".off";
  entry.label = label;
  entry.vertices = mesh.num_vertices();
  entry.faces = mesh.num_faces();
  entry.correspondence_file = "gt/" + id + ".txt";
  entry.side_file = "side/" + id + ".txt";
  entry.source = "synthetic";
  write_off(folder / entry.file, mesh);
  entry.sha256 = sha256_file(folder / entry.file);
  write_vertex_ints(folder / entry.correspondence_file, correspondence);
  write_vertex_ints(folder / entry.side_file, side);
  return entry;
}

void write_template(const std::filesystem::path& folder, const ClassTemplate& tpl) {
  TriMesh mesh = tpl.rest;
  center_and_normalize_area(mesh);
  require_valid(mesh, "template_" + tpl.skeleton.name);
  write_off(folder / ("meshes/template_" + tpl.skeleton.name + ".off"), mesh);
}

std::vector<ClassTemplate> build_templates(const std::vector<Skeleton>& classes,
                                           const SyntheticOptions& options, const std::string& view) {
  std::vector<ClassTemplate> templates(classes.size());
  Progress progress("synthetic:templates " + view, classes.size(), "classes");
  parallel_for(classes.size(), [&](std::size_t i) {
    templates[i] = build_template(classes[i], options, mesher_seed(options, i));
    progress.tick();
  });
  return templates;
}

void generate_faust(const std::filesystem::path& folder, const SyntheticOptions& options,
                    SyntheticSummary& summary) {
  const std::vector<ClassTemplate> templates = build_templates({make_human()}, options, "synth_faust_reg");
  const ClassTemplate& tpl = templates[0];
  write_template(folder, tpl);
  const Rng base(options.seed);
  const int subjects = options.faust_subjects, poses = options.faust_poses;
  std::vector<Proportions> subject_proportions;
  std::vector<TriMesh> subject_meshes;  // each subject at rest, without nuisance
  for (int s = 0; s < subjects; ++s) {
    Rng rng = base.split(kStreamFaustSubject + static_cast<std::uint64_t>(s));
    subject_proportions.push_back(random_proportions(tpl.skeleton, options.subject_variation, rng));
    subject_meshes.push_back(apply_subject(tpl, make_subject(tpl.skeleton, subject_proportions.back())));
  }
  // FAUST-like: every subject performs the same poses, up to a small personal deviation.
  std::vector<PoseParameters> shared_poses;
  for (int p = 0; p < poses; ++p) {
    Rng rng = base.split(kStreamFaustPose + static_cast<std::uint64_t>(p));
    shared_poses.push_back(random_pose(tpl.skeleton, rng));
  }
  const auto edges = edge_list(tpl.rest);
  std::vector<int> identity(static_cast<std::size_t>(tpl.rest.num_vertices()));
  std::iota(identity.begin(), identity.end(), 0);
  const std::size_t total = static_cast<std::size_t>(subjects * poses);
  std::vector<WrittenShape> written(total);
  Progress progress("synthetic:shapes synth_faust_reg", total, "shapes");
  parallel_for(total, [&](std::size_t index) {
    const int s = static_cast<int>(index) / poses, p = static_cast<int>(index) % poses;
    Rng rng = base.split(kStreamFaustShape + index);
    const PoseParameters pose =
        jitter_pose(shared_poses[static_cast<std::size_t>(p)], options.pose_subject_jitter, rng);
    // This scan's subject: the subject's build times this shape's nuisance, then bumps.
    const Subject subject = make_subject(
        tpl.skeleton,
        with_nuisance(subject_proportions[static_cast<std::size_t>(s)], options.shape_nuisance, rng));
    TriMesh shaped = apply_subject(tpl, subject);
    add_bumps(shaped, tpl, options.shape_nuisance, rng);
    TriMesh posed = apply_pose(shaped, tpl, subject, pose, options.pose_variation);
    written[index].distortion = edge_distortion(posed, subject_meshes[static_cast<std::size_t>(s)], edges);
    add_normal_noise(posed, options.noise_fraction * mean_edge_length(posed), rng);
    const std::string id = "s" + two_digits(s) + "_p" + two_digits(p);
    written[index].entry =
        write_shape(folder, id, "subject_" + two_digits(s), std::move(posed), identity, tpl.side);
    progress.tick();
  });

  Manifest manifest;
  manifest.name = "synth_faust_reg";
  manifest.description =
      "Built-in synthetic stand-in for FAUST-Reg: one humanoid template topology, " +
      std::to_string(subjects) + " subjects x " + std::to_string(poses) +
      " poses (subject proportions by per-bone scaling, variation " +
      format_number(options.subject_variation) + "; per-shape non-isometric nuisance " +
      format_number(options.shape_nuisance) +
      " on girth, bone length and smooth bumps; poses by linear blend skinning); labels are subjects; "
      "correspondence is the identity onto meshes/template_human.off.";
  manifest.label_kind = "subject";
  manifest.synthetic = true;
  manifest.reference_file = "meshes/template_human.off";
  manifest.generator = generator_string(options);
  double distortion = 0, vertices = 0;
  for (const WrittenShape& w : written) {
    manifest.shapes.push_back(w.entry);
    distortion += w.distortion;
    vertices += w.entry.vertices;
  }
  write_manifest(folder / "manifest.yaml", manifest);
  summary.shapes = static_cast<int>(total);
  summary.classes = subjects;
  summary.mean_vertices = total ? vertices / static_cast<double>(total) : 0;
  summary.mean_edge_length_distortion = total ? distortion / static_cast<double>(total) : 0;
}

// Largest-remainder split of `total` shapes over the first min(total, #classes) classes.
std::vector<int> tosca_class_sizes(int total) {
  const int classes = std::min<int>(total, static_cast<int>(kClassWeights.size()));
  std::vector<int> sizes(static_cast<std::size_t>(classes), 1);
  double weight_sum = 0;
  for (int c = 0; c < classes; ++c) weight_sum += kClassWeights[static_cast<std::size_t>(c)];
  const int extra = total - classes;
  std::vector<std::pair<double, int>> remainders;
  int assigned = 0;
  for (int c = 0; c < classes; ++c) {
    const double share = extra * kClassWeights[static_cast<std::size_t>(c)] / weight_sum;
    const int whole = static_cast<int>(std::floor(share));
    sizes[static_cast<std::size_t>(c)] += whole;
    assigned += whole;
    remainders.emplace_back(-(share - whole), c);
  }
  std::sort(remainders.begin(), remainders.end());
  for (int k = 0; k < extra - assigned; ++k)
    ++sizes[static_cast<std::size_t>(remainders[static_cast<std::size_t>(k)].second)];
  return sizes;
}

void generate_tosca(const std::filesystem::path& folder, const SyntheticOptions& options,
                    SyntheticSummary& summary) {
  const std::vector<int> sizes = tosca_class_sizes(options.tosca_shapes);
  const std::vector<Skeleton> all = tosca_classes(options.tosca_variant_variation, options.seed);
  const std::vector<Skeleton> classes(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(sizes.size()));
  const std::vector<ClassTemplate> templates = build_templates(classes, options, "synth_tosca");
  for (const ClassTemplate& tpl : templates) write_template(folder, tpl);

  struct Job {
    std::size_t class_slot;
    int index_in_class;
  };
  std::vector<Job> jobs;
  for (std::size_t c = 0; c < sizes.size(); ++c)
    for (int j = 0; j < sizes[c]; ++j) jobs.push_back({c, j});
  std::vector<std::vector<std::pair<int, int>>> edges;
  for (const ClassTemplate& tpl : templates) edges.push_back(edge_list(tpl.rest));

  const Rng base(options.seed);
  std::vector<WrittenShape> written(jobs.size());
  Progress progress("synthetic:shapes synth_tosca", jobs.size(), "shapes");
  parallel_for(jobs.size(), [&](std::size_t index) {
    const Job& job = jobs[index];
    const ClassTemplate& tpl = templates[job.class_slot];
    Rng rng = base.split(kStreamToscaShape + 1000 * job.class_slot +
                         static_cast<std::uint64_t>(job.index_in_class));
    // A TOSCA class is one character: a small per-shape build spread, then the per-shape nuisance.
    const Proportions build = random_proportions(tpl.skeleton, options.tosca_shape_variation, rng);
    const Subject subject = make_subject(tpl.skeleton, with_nuisance(build, options.shape_nuisance, rng));
    TriMesh shaped = apply_subject(tpl, subject);
    add_bumps(shaped, tpl, options.shape_nuisance, rng);
    const PoseParameters pose = random_pose(tpl.skeleton, rng);
    const TriMesh posed = apply_pose(shaped, tpl, subject, pose, options.pose_variation);
    const TriMesh at_rest = apply_subject(tpl, make_subject(tpl.skeleton, build));
    written[index].distortion = edge_distortion(posed, at_rest, edges[job.class_slot]);
    // Independent remeshing at a jittered resolution: a new topology and vertex count per shape.
    const double jitter = 1.0 + options.tosca_edge_jitter * rng.uniform(-1, 1);
    const double edge = target_edge(options) * jitter * std::sqrt(surface_area(posed));
    TriMesh remeshed = synthetic_detail::isotropic_remesh(posed, edge, kRemeshIterations);
    // Ground truth by projection onto the posed class template (indices into the template).
    const std::vector<int> correspondence =
        synthetic_detail::nearest_corner_of_closest_face(posed, remeshed.V);
    std::vector<int> side(correspondence.size());
    for (std::size_t v = 0; v < side.size(); ++v)
      side[v] = tpl.side[static_cast<std::size_t>(correspondence[v])];
    add_normal_noise(remeshed, options.noise_fraction * mean_edge_length(remeshed), rng);
    const std::string id = tpl.skeleton.name + "_" + two_digits(job.index_in_class);
    if (options.write_posed_templates) {
      // The transform center_and_normalize_area will apply to the shape, applied to the template.
      const Eigen::RowVector3d centroid = area_weighted_centroid(remeshed);
      const double scale = 1.0 / std::sqrt(surface_area(remeshed));
      TriMesh posed_copy = posed;
      posed_copy.V = (posed.V.rowwise() - centroid) * scale;
      write_off(folder / ("posed/" + id + ".off"), posed_copy);
    }
    written[index].entry =
        write_shape(folder, id, tpl.skeleton.name, std::move(remeshed), correspondence, side);
    progress.tick();
  });

  Manifest manifest;
  manifest.name = "synth_tosca";
  manifest.description =
      "Built-in synthetic stand-in for TOSCA: " + std::to_string(jobs.size()) + " articulated shapes in " +
      std::to_string(sizes.size()) +
      " classes (8 limb structures; near-duplicate classes: human_a/b/c differ by class-level proportions, "
      "variation " +
      format_number(options.tosca_variant_variation) +
      ", dog/wolf by a hand-set build; per-shape build spread " +
      format_number(options.tosca_shape_variation) + " and non-isometric nuisance " +
      format_number(options.shape_nuisance) +
      "), each independently remeshed; labels are classes. The correspondence file of a shape "
      "indexes the vertices of its class template meshes/template_<label>.off (ground truth by "
      "projection onto the posed template); there is no single reference shape.";
  manifest.label_kind = "class";
  manifest.synthetic = true;
  manifest.generator = generator_string(options);
  double distortion = 0, vertices = 0;
  for (const WrittenShape& w : written) {
    manifest.shapes.push_back(w.entry);
    distortion += w.distortion;
    vertices += w.entry.vertices;
  }
  write_manifest(folder / "manifest.yaml", manifest);
  summary.shapes = static_cast<int>(jobs.size());
  summary.classes = static_cast<int>(sizes.size());
  summary.mean_vertices = jobs.empty() ? 0 : vertices / static_cast<double>(jobs.size());
  summary.mean_edge_length_distortion = jobs.empty() ? 0 : distortion / static_cast<double>(jobs.size());
}

std::string summary_line(const SyntheticSummary& s) {
  std::ostringstream out;
  out.precision(17);
  // No timing here: the stamp, like every other file, depends on the options only.
  out << s.shapes << ' ' << s.classes << ' ' << s.mean_vertices << ' ' << s.mean_edge_length_distortion;
  return out.str();
}

void check_options(const SyntheticOptions& o) {
  if (o.faust_subjects < 1 || o.faust_poses < 1 || o.tosca_shapes < 1)
    throw InvalidInputError(
        "synthetic options: faust_subjects, faust_poses and tosca_shapes must be positive");
  if (o.target_edge_length < 0 || o.target_edge_length > 0.2)
    throw InvalidInputError(
        "synthetic options: target_edge_length must be in [0, 0.2] (area-normalised units)");
  if (o.subject_variation < 0 || o.subject_variation > 0.5 || o.pose_variation < 0 ||
      o.pose_variation > 1.5 || o.pose_subject_jitter < 0 || o.noise_fraction < 0 ||
      o.noise_fraction > 0.05 || o.tosca_edge_jitter < 0 || o.tosca_edge_jitter > 0.5 ||
      o.shape_nuisance < 0 || o.shape_nuisance > 0.3 || o.tosca_shape_variation < 0 ||
      o.tosca_shape_variation > 0.5 || o.tosca_variant_variation < 0 || o.tosca_variant_variation > 0.5)
    throw InvalidInputError("synthetic options: a variation level is out of its range");
}

}  // namespace synthetic_detail

using namespace synthetic_detail;

namespace {

// A per-process staging folder name beside the view's folder.
std::string fmt_staging_name(const std::string& view) {
  const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
  return "." + view + ".staging-" + std::to_string(::getpid()) + "-" + std::to_string(ticks);
}

bool complete_with_hash(const std::filesystem::path& folder, const std::string& hash) {
  const std::filesystem::path stamp = folder / ".complete";
  if (!std::filesystem::exists(stamp) || !std::filesystem::exists(folder / "manifest.yaml")) return false;
  std::istringstream in(read_file(stamp));
  std::string stored;
  in >> stored;
  return stored == hash;
}

}  // namespace

std::string synthetic_options_tag(const SyntheticOptions& options) {
  return options_hash("options", options).substr(0, 12);
}

std::filesystem::path ensure_synthetic_view(const std::filesystem::path& root, const std::string& view,
                                            const SyntheticOptions& options, SyntheticSummary* summary) {
  if (std::find(kSyntheticViews.begin(), kSyntheticViews.end(), view) == kSyntheticViews.end())
    throw UnknownNameError("synthetic view '" + view + "': expected synth_faust_reg or synth_tosca");
  check_options(options);
  const std::filesystem::path folder = root / view;
  const std::filesystem::path stamp = folder / ".complete";
  const std::filesystem::path manifest_path = folder / "manifest.yaml";
  const std::string hash = options_hash(view, options);

  SyntheticSummary result;
  result.view = view;
  if (std::filesystem::exists(stamp) && std::filesystem::exists(manifest_path)) {
    std::istringstream in(read_file(stamp));
    std::string stored_hash;
    in >> stored_hash >> result.shapes >> result.classes >> result.mean_vertices >>
        result.mean_edge_length_distortion;
    if (stored_hash == hash && in) {
      result.seconds = 0;  // reused, nothing generated
      if (summary) *summary = result;
      return manifest_path;
    }
  }
  // Missing, stale or partial (no stamp): generate from scratch into a private folder and rename
  // it into place, so concurrent processes (sharded runs) never see or delete a half-written view.
  const std::filesystem::path staging = root / fmt_staging_name(view);
  std::filesystem::remove_all(staging);
  const auto start = std::chrono::steady_clock::now();
  try {
    std::filesystem::create_directories(staging / "meshes");
    std::filesystem::create_directories(staging / "gt");
    std::filesystem::create_directories(staging / "side");
    if (options.write_posed_templates && view == "synth_tosca")
      std::filesystem::create_directories(staging / "posed");
    if (view == "synth_faust_reg")
      generate_faust(staging, options, result);
    else
      generate_tosca(staging, options, result);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_file_atomic(staging / ".complete",
                      hash + "\n" + summary_line(result) + "\n");  // marks the folder complete
  } catch (const std::filesystem::filesystem_error& error) {
    // A failed generation (e.g. a full disk) leaves no partial folder behind for anyone to find.
    std::error_code ignored;
    std::filesystem::remove_all(staging, ignored);
    if (error.code().value() == ENOSPC || error.code().value() == EDQUOT)
      throw StorageError(error.path1().string() + ": no space left on device (" + error.code().message() +
                         ")");
    throw;
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove_all(staging, ignored);
    throw;
  }
  std::error_code error;
  std::filesystem::rename(staging, folder, error);
  if (error) {
    // Another process finished first (keep its copy) or a stale partial folder is in the way.
    if (complete_with_hash(folder, hash)) {
      std::filesystem::remove_all(staging);
      if (summary) *summary = result;
      return manifest_path;
    }
    std::filesystem::remove_all(folder);
    std::filesystem::rename(staging, folder);
  }
  log_info(
      "synthetic " + view + ": " + std::to_string(result.shapes) + " shapes, " +
      std::to_string(result.classes) + " labels, " + std::to_string(static_cast<int>(result.mean_vertices)) +
      " vertices on average, mean edge distortion " + std::to_string(result.mean_edge_length_distortion));
  if (summary) *summary = result;
  return manifest_path;
}

TriMesh synthetic_benchmark_mesh(int target_vertices, std::uint64_t seed) {
  if (target_vertices < 100 || target_vertices > 2000000)
    throw InvalidInputError("synthetic_benchmark_mesh: target_vertices must be in [100, 2000000]");
  const Skeleton human = make_human();
  SyntheticOptions options;
  options.seed = seed;
  // Unit area, near-equilateral triangles: about two faces of area (√3/4) l² per vertex.
  const double target = static_cast<double>(target_vertices);
  const double unit_edge = std::sqrt(2.0 / (std::sqrt(3.0) * target));
  const TriMesh dense = mesh_skeleton_dense(human, unit_edge, mesher_seed(options, 0));
  double edge = unit_edge * std::sqrt(surface_area(dense));
  TriMesh best;
  for (int attempt = 0; attempt < 6; ++attempt) {
    TriMesh mesh = synthetic_detail::isotropic_remesh(dense, edge, kRemeshIterations);
    const double count = mesh.num_vertices();
    if (best.num_vertices() == 0 || std::abs(count - target) < std::abs(best.num_vertices() - target))
      best = std::move(mesh);
    if (std::abs(count - target) <= 0.01 * target) break;
    edge *= std::sqrt(count / target);  // vertex count scales as 1 / l²
  }
  if (std::abs(best.num_vertices() - target) > 0.01 * target)
    log_warning("synthetic_benchmark_mesh: " + std::to_string(best.num_vertices()) + " vertices, target " +
                std::to_string(target_vertices));
  center_and_normalize_area(best);
  require_valid(best, "synthetic benchmark mesh");
  return best;
}

}  // namespace pr
