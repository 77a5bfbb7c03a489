// Recipe: the remeshed FAUST_r, SCAPE_r and TOSCA_r with .vts template correspondences, and the
// reader of the template correspondence it writes (prepare.h, prepare_remeshed).
#include <algorithm>
#include <map>
#include <set>

#include "core/errors.h"
#include "core/log.h"
#include "data/prepare/internal.h"

namespace pr {
namespace fs = std::filesystem;
using namespace prepare_detail;

fs::path prepare_remeshed(const std::string& requested_name, const fs::path& raw_dir,
                          const PrepareOptions& options) {
  std::string name = lowercase(requested_name);
  std::replace(name.begin(), name.end(), '-', '_');
  if (name != "faust_r" && name != "scape_r" && name != "tosca_r")
    throw UnknownNameError("remeshed dataset '" + requested_name + "': expected faust_r, scape_r or tosca_r");
  const std::string expected = "the " + name +
                               " remeshed meshes (.off, e.g. under shapes/ or off/) with one .vts "
                               "file per shape (e.g. under corres/ or vts/)";
  require_directory(raw_dir, expected);
  std::map<std::string, fs::path> vts_by_stem;
  for (const fs::path& path : files_under(raw_dir)) {
    if (lowercase_extension(path) != ".vts") continue;
    const auto [previous, inserted] = vts_by_stem.emplace(path.stem().string(), path);
    if (!inserted) throw DatasetError(path.string() + ": duplicates " + previous->second.string());
  }
  std::vector<RawShape> raws;
  std::set<std::string> used_vts;
  for (const fs::path& path : mesh_files_under(raw_dir, options.data_root / name)) {
    RawShape raw;
    raw.id = path.stem().string();
    raw.source = path;
    const auto vts = vts_by_stem.find(raw.id);
    if (vts == vts_by_stem.end())
      throw DatasetError(path.string() + ": no matching " + raw.id + ".vts under " + raw_dir.string() +
                         " (expected one .vts correspondence file per shape)");
    raw.vts = vts->second;
    used_vts.insert(raw.id);
    const StemParts parts = split_trailing_number(raw.id);
    if (name == "faust_r") {
      if (parts.number < 0)
        throw DatasetError(path.string() +
                           ": file stem has no trailing shape number (expected e.g. tr_reg_042)");
      raw.label = "subject_" + std::to_string(parts.number / 10);  // 10 subjects × 10 poses, in order
    } else if (name == "scape_r") {
      raw.label = "scape";
    } else {
      raw.label = parts.prefix;
      if (parts.number < 0 || raw.label.empty())
        throw DatasetError(path.string() + ": file stem is not <class><number> (expected e.g. cat0)");
    }
    raws.push_back(std::move(raw));
  }
  if (raws.empty())
    throw DatasetError(raw_dir.string() + ": no .off/.ply/.obj meshes found (expected " + expected + ")");
  for (const auto& [stem, path] : vts_by_stem)
    if (used_vts.count(stem) == 0) log_warning(path.string() + ": no mesh with this stem; ignored");
  sort_by_stem(raws);
  require_unique_ids(raws);

  Manifest manifest;
  manifest.name = name;
  manifest.description =
      name + " (remeshed; labels = " +
      (name == "faust_r"   ? "subject_<n / 10>"
       : name == "scape_r" ? "one label 'scape'"
                           : "class = stem without digits") +
      "); gt/<id>.txt: per processed vertex, the 0-based template vertex (smallest t with vts[t] = v, -1 "
      "none); "
      "vts/<id>.txt: per template vertex t, the 0-based processed vertex (-1 = removed by validation)";
  manifest.label_kind = name == "tosca_r" ? "class" : "subject";
  manifest.generator = generator_string("prepare_remeshed " + name);
  return run_preparation(std::move(manifest), raws, options, GroundTruth::template_vts);
}

fs::path template_correspondence_path(const Manifest& manifest, const ShapeEntry& shape) {
  return manifest.folder / "vts" / (shape.id + ".txt");
}

std::vector<int> read_template_correspondence(const Manifest& manifest, const ShapeEntry& shape) {
  const fs::path path = template_correspondence_path(manifest, shape);
  if (!fs::exists(path))
    throw DatasetError(path.string() + ": missing (shape '" + shape.id + "' of '" + manifest.name +
                       "' has no template correspondence; prepared by prepare_remeshed?)");
  std::vector<int> map = read_vertex_ints(path, -1);
  for (std::size_t t = 0; t < map.size(); ++t)
    if (map[t] < -1 || map[t] >= shape.vertices)
      throw DatasetError(path.string() + ": value " + std::to_string(t + 1) + ": vertex " +
                         std::to_string(map[t]) + " out of range -1.." + std::to_string(shape.vertices - 1));
  return map;
}

}  // namespace pr
