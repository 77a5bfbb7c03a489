#include "matching/zoomout.h"

#include <algorithm>
#include <string>

#include "core/errors.h"
#include "matching/functional_map.h"

namespace pr {

ZoomOutResult zoomout(const Mat& C_init, const Spectrum& source, const Spectrum& target,
                      const Vec& target_mass, const ZoomOutOptions& options) {
  if (options.step < 1) throw InvalidInputError("zoomout: step must be ≥ 1");
  if (options.k_init < 0) throw InvalidInputError("zoomout: k_init must be ≥ 0");
  if (C_init.rows() < 1 || C_init.cols() < 1)
    throw InvalidInputError("zoomout: empty initial functional map");
  if (options.k_init > std::min(C_init.rows(), C_init.cols()))
    throw InvalidInputError("zoomout: k_init=" + std::to_string(options.k_init) +
                            " exceeds the initial map's size " + std::to_string(C_init.rows()) + "×" +
                            std::to_string(C_init.cols()));
  Mat C = options.k_init > 0 ? Mat(C_init.topLeftCorner(options.k_init, options.k_init)) : C_init;
  if (options.k_final < std::max(C.rows(), C.cols()))
    throw InvalidInputError("zoomout: k_final=" + std::to_string(options.k_final) +
                            " is smaller than the initial map (" + std::to_string(C.rows()) + "×" +
                            std::to_string(C.cols()) + ")");
  if (options.k_final > source.vectors.cols() || options.k_final > target.vectors.cols())
    throw InvalidInputError("zoomout: k_final=" + std::to_string(options.k_final) +
                            " needs that many eigenpairs (source " + std::to_string(source.vectors.cols()) +
                            ", target " + std::to_string(target.vectors.cols()) + ")");
  ZoomOutResult result;
  const auto growth = std::max(options.k_final - C.rows(), options.k_final - C.cols());
  const int iterations = static_cast<int>((growth + options.step - 1) / options.step);
  while (C.rows() < options.k_final || C.cols() < options.k_final) {
    const std::vector<int> p2p = point_map_from_fmap(C, source, target);
    const int k_target = static_cast<int>(std::min<Eigen::Index>(C.rows() + options.step, options.k_final));
    const int k_source = static_cast<int>(std::min<Eigen::Index>(C.cols() + options.step, options.k_final));
    C = fmap_from_point_map(p2p, source, target, target_mass, k_source, k_target);
    ++result.iterations;
    if (options.on_iteration) options.on_iteration(result.iterations, iterations);
  }
  result.point_map = point_map_from_fmap(C, source, target);
  result.C = std::move(C);
  return result;
}

}  // namespace pr
