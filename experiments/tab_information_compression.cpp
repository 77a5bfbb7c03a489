// tab:information-compression: what the six moments keep of the seed-response distribution (PCA-6
// variance of the sorted responses, held-out ridge R² from moments to sorted responses) and the
// soft-Voronoi entropy / top1–top2 margin, per dataset and DGM scale.
#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "common.h"
#include "core/parallel.h"
#include "core/rng.h"
#include "descriptors/dgm.h"
#include "diagnostics/ridge.h"
#include "diagnostics/soft_voronoi.h"
#include "experiments.h"
#include "repro/cache.h"
#include "repro/stages.h"

namespace pr::experiments {

namespace {

// Fraction of the total variance of the rows of X captured by its top `components` principal axes.
double pca_variance_fraction(const Mat& X, int components) {
  const Mat centered = X.rowwise() - X.colwise().mean();
  const Mat covariance = centered.transpose() * centered / static_cast<double>(X.rows());
  const Vec eigenvalues =
      Eigen::SelfAdjointEigenSolver<Mat>(covariance, Eigen::EigenvaluesOnly).eigenvalues();
  const double total = eigenvalues.sum();
  double top = 0;
  for (int i = 0; i < std::min<int>(components, static_cast<int>(eigenvalues.size())); ++i)
    top += eigenvalues(eigenvalues.size() - 1 - i);  // ascending order: the largest are last
  return total > 0 ? top / total : 1.0;
}

}  // namespace

ExperimentOutput run_tab_information_compression(ExperimentContext& context) {
  const ConfigNode& config = context.config;
  auto columns = read_dataset_columns(context, config["datasets"]);
  const DescriptorSpec spec = descriptor_from_method(context, config["descriptor"]);
  config["descriptor"].reject_unknown();
  if (spec.family() != DescriptorFamily::dgm || spec.dgm().scales_from_spectrum)
    config["descriptor"].fail("needs a DGM descriptor with fixed scales");
  const ConfigNode sampling = config["sampling"];
  const int shapes = static_cast<int>(sampling.get_int("shapes", 10));
  const int vertices = static_cast<int>(sampling.get_int("vertices_per_shape", 200));
  const auto seed = static_cast<std::uint64_t>(sampling.get_int("seed", 13));
  const double train_fraction = sampling.get_double("train_fraction", 0.7);
  sampling.reject_unknown();
  const int components = static_cast<int>(config.get_int("pca_components", 6));
  const double lambda = config.get_double("ridge_lambda", 1e-3);
  const double temperature = config.get_double("temperature", 0.01);
  const bool normalized = config.get_choice("entropy", {"normalized", "nats"}, "normalized") == "normalized";
  if (vertices < 2 || shapes < 1 || !(train_fraction > 0 && train_fraction < 1) || !(lambda > 0) ||
      !(temperature > 0))
    config.fail("sampling/ridge/temperature values out of range");
  ExperimentOutput output = open_table_run(context, columns);
  const nlohmann::json published = published_values(context);
  const std::size_t scales = spec.dgm().heat.scales.size();

  Table table = paper_table(context);
  table.columns = {Column{"dataset", {}, "l", false},
                   Column{"scale", {}, "c", false},
                   Column{"", {{"PCA-6 var.", Direction::higher}}, "c", false},
                   Column{"", {{"moment $R^2$", Direction::higher}}, "c", false},
                   Column{"soft entropy", {}, "c", false},
                   Column{"top1--top2 margin", {}, "c", false}};
  for (const auto& column : columns) {
    if (!column.manifest) {
      for (std::size_t j = 0; j < scales; ++j) {
        Row row;
        row.cells = {Cell::text(column.name), Cell::number(spec.dgm().heat.scales[j], 2)};
        pad_with_not_available(row, table);
        table.rows.push_back(std::move(row));
      }
      continue;
    }
    const Manifest& dataset = *column.manifest;
    const auto indices = spread_indices(dataset.shapes.size(), shapes);
    // Per scale: sampled sorted responses and their moments, and the soft-Voronoi means.
    std::vector<std::vector<Mat>> sorted(scales), moments(scales);
    std::vector<double> entropy(scales, 0.0), margin(scales, 0.0);
    // Per shape (cached, keyed by the DGM descriptor's key and the sampling): the sampled rows of
    // each scale, sorted, and the soft-Voronoi mean entropy and margin per scale.
    std::vector<std::vector<Mat>> shape_rows(indices.size());
    std::vector<Mat> shape_soft(indices.size());
    parallel_for(indices.size(), [&](std::size_t s) {
      const std::size_t index = indices[s];
      const nlohmann::json sampling_config = {{"vertices", vertices},
                                              {"seed", seed},
                                              {"index", index},
                                              {"temperature", temperature},
                                              {"normalized_entropy", normalized}};
      const std::string key = cache_key(stages::kCompressionSamples, 1, sampling_config,
                                        {context.workspace.descriptor_key(dataset, index, spec)});
      const std::string blob = context.workspace.cache().blob(stages::kCompressionSamples, key, [&] {
        const ShapeGeometry& g = context.workspace.geometry(dataset, index);
        const DgmFields fields = compute_dgm_fields(g.mesh, g.L, g.mass(spec.mass), g.graph, spec.dgm());
        Rng rng = Rng(seed).split(index);
        const std::vector<int> order = random_permutation(g.mesh.num_vertices(), rng);
        const int count = std::min(vertices, g.mesh.num_vertices());
        PayloadWriter out;
        Mat soft_means(2, static_cast<Eigen::Index>(scales));
        for (std::size_t j = 0; j < scales; ++j) {
          const Mat& phi = fields.fields[j];
          Mat rows(count, phi.cols());
          for (int r = 0; r < count; ++r) {
            Vec values = phi.row(order[static_cast<std::size_t>(r)]).transpose();
            std::sort(values.data(), values.data() + values.size());
            rows.row(r) = values.transpose();
          }
          out.add(rows);
          const SoftVoronoiStats soft = soft_voronoi_stats(phi, temperature, normalized);
          soft_means(0, static_cast<Eigen::Index>(j)) = soft.mean_entropy;
          soft_means(1, static_cast<Eigen::Index>(j)) = soft.mean_margin;
        }
        return out.add(soft_means).bytes();
      });
      PayloadReader in(blob);
      for (std::size_t j = 0; j < scales; ++j) shape_rows[s].push_back(in.matrix());
      shape_soft[s] = in.matrix();
    });
    for (std::size_t s = 0; s < indices.size(); ++s) {  // index order: the sums do not depend on threads
      for (std::size_t j = 0; j < scales; ++j) {
        sorted[j].push_back(shape_rows[s][j]);
        moments[j].push_back(
            seed_moments(shape_rows[s][j], spec.dgm().moments));  // moments of the same k values
        entropy[j] += shape_soft[s](0, static_cast<Eigen::Index>(j)) / static_cast<double>(indices.size());
        margin[j] += shape_soft[s](1, static_cast<Eigen::Index>(j)) / static_cast<double>(indices.size());
      }
    }
    for (std::size_t j = 0; j < scales; ++j) {
      const auto stack = [](const std::vector<Mat>& blocks) {
        Eigen::Index rows = 0;
        for (const Mat& b : blocks) rows += b.rows();
        Mat out(rows, blocks.front().cols());
        Eigen::Index at = 0;
        for (const Mat& b : blocks) {
          out.middleRows(at, b.rows()) = b;
          at += b.rows();
        }
        return out;
      };
      const Mat responses = stack(sorted[j]), features = stack(moments[j]);
      // Held-out rows: a seeded shuffle of all sampled rows; standardisation fitted on the training rows.
      Rng rng = Rng(seed).split(1000 + j);
      const std::vector<int> order = random_permutation(static_cast<int>(responses.rows()), rng);
      const auto train_rows =
          static_cast<Eigen::Index>(train_fraction * static_cast<double>(responses.rows()));
      Mat x_train(train_rows, features.cols()), y_train(train_rows, responses.cols());
      Mat x_test(responses.rows() - train_rows, features.cols()),
          y_test(responses.rows() - train_rows, responses.cols());
      for (Eigen::Index r = 0; r < responses.rows(); ++r) {
        const int source = order[static_cast<std::size_t>(r)];
        if (r < train_rows) {
          x_train.row(r) = features.row(source);
          y_train.row(r) = responses.row(source);
        } else {
          x_test.row(r - train_rows) = features.row(source);
          y_test.row(r - train_rows) = responses.row(source);
        }
      }
      const Standardizer sx = fit_standardizer(x_train), sy = fit_standardizer(y_train);
      const RidgeModel model = fit_ridge(standardize(sx, x_train), standardize(sy, y_train), lambda);
      const double r2 = r_squared(standardize(sy, y_test), predict(model, standardize(sx, x_test)));
      const double pca = pca_variance_fraction(responses, components);
      Row row;
      row.cells = {Cell::text(column.name),  Cell::number(spec.dgm().heat.scales[j], 2),
                   Cell::number(pca),        Cell::number(r2),
                   Cell::number(entropy[j]), Cell::number(margin[j])};
      table.rows.push_back(std::move(row));
      record_value(output, published, column, fmt::format("t={:g}", spec.dgm().heat.scales[j]),
                   {{"pca_variance", pca},
                    {"moment_r2", r2},
                    {"soft_entropy", entropy[j]},
                    {"margin", margin[j]},
                    {"sampled_rows", responses.rows()},
                    {"shapes", indices.size()}});
    }
  }
  output.table = std::move(table);
  return output;
}

}  // namespace pr::experiments
