// The datasets `data status` knows: where each is, where to download it, how to prepare it.
#include <cstdlib>

#include "data/manifest.h"
#include "data/prepare.h"

namespace pr {
namespace fs = std::filesystem;

fs::path default_data_root() {
  const char* env = std::getenv("PAPER_REPRO_DATA");
  if (env != nullptr && *env != '\0') return fs::path(env);
  return fs::path("data");
}

const char* to_string(DatasetState state) {
  switch (state) {
    case DatasetState::missing:
      return "missing";
    case DatasetState::raw_present:
      return "raw_present";
    case DatasetState::prepared:
      return "prepared";
  }
  return "unknown";
}

std::vector<DatasetStatus> dataset_status(const fs::path& data_root) {
  // Paper, Data availability paragraph (sources), Table tab:datasets (roles).
  const std::vector<std::pair<std::string, std::string>> known = {
      {"faust_reg",
       "MPI-FAUST from http://faust.is.tue.mpg.de (registration required); unpack into raw/faust_reg, then "
       "`paper_repro data prepare faust-reg --raw <dir>`"},
      {"tosca",
       "TOSCA high-resolution (.mat or ASCII .vert/.tri) from "
       "http://tosca.cs.technion.ac.il/book/resources_data.html; "
       "unpack into raw/tosca, then `paper_repro data prepare tosca --raw <dir>`"},
      {"kids",
       "Kids (Rodola et al. 2014) from the TUM Computer Vision Group page "
       "https://cvg.cit.tum.de/data/datasets/kids "
       "(OFF meshes); unpack into raw/kids, then `paper_repro data prepare kids --raw <dir>`; 32 shapes, 2 "
       "labels "
       "(subjects) in the paper"},
      {"shrec20b",
       "SHREC'20 non-isometric correspondence benchmark, subset B, high-resolution models, from "
       "http://robertodyke.com/shrec2020/; unpack into raw/shrec20b, then `paper_repro data prepare shrec20b "
       "--raw "
       "<dir>`; 14 shapes, 11 labels in the paper"},
      {"scape",
       "SCAPE registered meshes mesh000-mesh070 (Anguelov et al. 2005; the paper names no download site); "
       "unpack into "
       "raw/scape, then `paper_repro data prepare scape --raw <dir>`; not used for class retrieval: a single "
       "label, "
       "correspondence-oriented use only"},
      {"faust_r",
       "FAUST_r, remeshed FAUST with .vts template correspondences (functional-map literature, e.g. Ren et "
       "al. 2018; "
       "not used by the paper); unpack into raw/faust_r, then `paper_repro data prepare faust_r --raw "
       "<dir>`"},
      {"scape_r",
       "SCAPE_r, remeshed SCAPE with .vts template correspondences (functional-map literature; not used by "
       "the "
       "paper); unpack into raw/scape_r, then `paper_repro data prepare scape_r --raw <dir>`"},
      {"tosca_r",
       "TOSCA_r, remeshed TOSCA with .vts template correspondences (functional-map literature; not used by "
       "the "
       "paper); unpack into raw/tosca_r, then `paper_repro data prepare tosca_r --raw <dir>`"},
  };
  std::vector<DatasetStatus> result;
  for (const auto& [name, hint] : known) {
    DatasetStatus status;
    status.name = name;
    status.download_hint = hint;
    const fs::path manifest_path = data_root / name / "manifest.yaml";
    const fs::path raw_dir = data_root / "raw" / name;
    if (fs::exists(manifest_path)) {
      status.state = DatasetState::prepared;
      status.where = manifest_path;
      try {
        status.shapes = static_cast<int>(read_manifest(manifest_path).shapes.size());
      } catch (const std::exception& e) {
        status.problem = e.what();
      }
    } else if (fs::is_directory(raw_dir)) {
      status.state = DatasetState::raw_present;
      status.where = raw_dir;
    } else {
      status.state = DatasetState::missing;
      status.where = raw_dir;
    }
    result.push_back(std::move(status));
  }
  return result;
}

}  // namespace pr
