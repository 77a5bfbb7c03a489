#include "repro/workspace.h"

namespace pr {

Workspace::Workspace(WorkspaceOptions options, RunRecord* record)
    : options_(std::move(options)),
      cache_(options_.cache_root / "entries", options_.use_cache),
      record_(record),
      shards_(options_.shard_index, options_.shard_count),
      datasets_({options_.data_root, options_.cache_root, options_.synthetic, options_.skip_bad}, record_),
      geometry_(cache_, record_),
      descriptors_(cache_, geometry_, shards_, record_),
      perturbed_(cache_, geometry_, shards_, record_),
      timer_(cache_, geometry_, descriptors_, shards_, options_.retime) {
  shards_.restrict_cache_writes(cache_);
}

std::string Workspace::unavailable_reason(const std::string& name) const {
  return datasets_.unavailable_reason(name);
}

const Manifest& Workspace::dataset(const std::string& name) { return datasets_.dataset(name); }

std::optional<SyntheticSummary> Workspace::synthetic_summary(const std::string& name) const {
  return datasets_.synthetic_summary(name);
}

const ShapeGeometry& Workspace::geometry(const Manifest& dataset, std::size_t index) {
  return geometry_.geometry(dataset, index);
}

std::shared_ptr<const Spectrum> Workspace::spectrum(const Manifest& dataset, std::size_t index,
                                                    const SpectrumOptions& options, MassType mass) {
  return geometry_.spectrum(dataset, index, options, mass);
}

std::shared_ptr<const Spectrum> Workspace::spectrum(const ShapeGeometry& geometry,
                                                    const SpectrumOptions& options, MassType mass) {
  return geometry_.spectrum(geometry, options, mass);
}

Vec Workspace::eigenvalues(const Manifest& dataset, std::size_t index, const SpectrumOptions& options,
                           MassType mass) {
  return geometry_.eigenvalues(dataset, index, options, mass);
}

std::string Workspace::spectrum_key(const Manifest& dataset, std::size_t index,
                                    const SpectrumOptions& options, MassType mass) {
  return geometry_.spectrum_key(dataset, index, options, mass);
}

Mat Workspace::raw_local_descriptor(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  return descriptors_.raw_local_descriptor(dataset, index, spec);
}

Mat Workspace::raw_local_descriptor(const ShapeGeometry& geometry, const DescriptorSpec& spec) {
  return descriptors_.raw_local_descriptor(geometry, spec);
}

std::string Workspace::descriptor_key(const Manifest& dataset, std::size_t index,
                                      const DescriptorSpec& spec) {
  return descriptors_.descriptor_key(dataset, index, spec);
}

std::vector<std::string> Workspace::descriptor_keys(const Manifest& dataset, const DescriptorSpec& spec) {
  return descriptors_.descriptor_keys(dataset, spec);
}

DgmDetails Workspace::dgm_details(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  return descriptors_.dgm_details(dataset, index, spec);
}

std::vector<DgmDetails> Workspace::all_dgm_details(const Manifest& dataset, const DescriptorSpec& spec) {
  return descriptors_.all_dgm_details(dataset, spec);
}

std::vector<Mat> Workspace::local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                              const std::vector<int>& fit_indices) {
  return descriptors_.local_descriptors(dataset, spec, fit_indices);
}

std::shared_ptr<const std::vector<Mat>> Workspace::recent_locals(
    const std::string& key, const std::function<std::vector<Mat>()>& load) {
  return descriptors_.recent_locals(key, load);
}

TriMesh Workspace::perturbed_mesh(const Manifest& dataset, std::size_t index,
                                  const Perturbation& perturbation) {
  return perturbed_.perturbed_mesh(dataset, index, perturbation);
}

std::vector<Mat> Workspace::perturbed_local_descriptors(const Manifest& dataset, const DescriptorSpec& spec,
                                                        const Perturbation& perturbation) {
  return perturbed_.perturbed_local_descriptors(dataset, spec, perturbation);
}

std::vector<std::string> Workspace::perturbed_descriptor_keys(const Manifest& dataset,
                                                              const DescriptorSpec& spec,
                                                              const Perturbation& perturbation) {
  return perturbed_.perturbed_descriptor_keys(dataset, spec, perturbation);
}

double Workspace::time_extraction(const Manifest& dataset, std::size_t index, const DescriptorSpec& spec) {
  return timer_.time_extraction(dataset, index, spec);
}

ExtractionTiming Workspace::extraction_timing(const Manifest& dataset, std::size_t index,
                                              const DescriptorSpec& spec) {
  return timer_.extraction_timing(dataset, index, spec);
}

}  // namespace pr
