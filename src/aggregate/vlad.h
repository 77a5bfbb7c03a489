#pragma once
// VLAD (Jégou et al. 2010): residual sums against a codebook, then the normalisations of
// docs/methods.md#vlad in this fixed order: signed square root → intra (per-cluster) L2 → global L2.
#include "aggregate/kmeans.h"

namespace pr {

struct VladOptions {
  bool signed_sqrt = true;  // power normalisation with α = 0.5
  bool intra_l2 = true;     // per-cluster L2 ("All about VLAD")
  bool global_l2 = true;
};

// local: n×d local descriptors of one shape. Returns clusters·d, cluster-major.
Vec vlad_encode(const KMeansModel& codebook, const Mat& local, const VladOptions& options = {});

}  // namespace pr
