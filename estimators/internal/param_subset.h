// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A subset of the parameters of xi (those a method estimates, those the data inform)
// and the submatrix of a 9 x 9 parameter matrix on it: one helper for crlb.cc and
// design_scores.cc.

#include <Eigen/Core>
#include <bitset>
#include <vector>

#include "estimators/model/calibration_model.h"

namespace mpcal::estimators {

// The indices j with subset[j] set, ascending.
inline std::vector<int> ParamIndices(const std::bitset<kNumParams>& subset) {
  std::vector<int> index;
  for (int j = 0; j < kNumParams; ++j) {
    if (subset[static_cast<std::size_t>(j)]) index.push_back(j);
  }
  return index;
}

// r(a, b) = m(index[a], index[b]).
inline Eigen::MatrixXd Restrict(const ParamMatrix& m, const std::vector<int>& index) {
  const auto p = static_cast<Eigen::Index>(index.size());
  Eigen::MatrixXd r(p, p);
  for (Eigen::Index a = 0; a < p; ++a) {
    for (Eigen::Index b = 0; b < p; ++b) r(a, b) = m(index[a], index[b]);
  }
  return r;
}

}  // namespace mpcal::estimators
