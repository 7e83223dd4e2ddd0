// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/design/design_scores.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>
#include <string>

#include "estimators/base/number_text.h"
#include "estimators/internal/param_subset.h"

namespace mpcal::estimators {
namespace {

// The reference parameter error: 1e-3 of SF, of K (bias) and a mrad.
constexpr double kReferenceFraction = 1e-3;

// D, A, E and the condition number from the eigenvalues of the scaled information
// restricted to the estimated parameters (all positive: the design identifies them).
DesignCriteria CriteriaOf(const Eigen::MatrixXd& scaled) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled,
                                                           Eigen::EigenvaluesOnly);
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  if (!(lambda[0] > 0.0) || !std::isfinite(lambda[lambda.size() - 1])) {
    throw std::logic_error(
        "ScoreDesign: identifiable design with a non-positive "
        "eigenvalue of the scaled information");
  }
  const auto p = static_cast<double>(lambda.size());
  DesignCriteria c;
  c.log_det = lambda.array().log().sum();
  c.d = std::exp(c.log_det / p);          // det(J_s)^(1/p)
  c.a = lambda.cwiseInverse().sum() / p;  // trace(J_s^-1) / p
  c.e = lambda[0];                        // lambda_min
  c.condition_number = lambda[lambda.size() - 1] / lambda[0];
  return c;
}

}  // namespace

ParamVector DefaultParameterScales(double K) {
  if (!std::isfinite(K) || K <= 0.0) {
    throw std::invalid_argument("DefaultParameterScales: K = " + NumberText(K) +
                                " must be finite and > 0");
  }
  ParamVector c = ParamVector::Constant(kReferenceFraction);  // SF [1], th [rad]
  c.segment<3>(kBiasX).setConstant(kReferenceFraction * K);   // b [sensor units]
  return c;
}

ParamVector ResolveParameterScales(const DesignScoreOptions& options, double K) {
  if (!options.parameter_scales) return DefaultParameterScales(K);
  const ParamVector& c = *options.parameter_scales;
  for (int j = 0; j < kNumParams; ++j) {
    if (!std::isfinite(c[j]) || c[j] <= 0.0) {
      throw std::invalid_argument("DesignScoreOptions.parameter_scales[" +
                                  std::string(ParamName(j)) + "] = " + NumberText(c[j]) +
                                  " must be finite and > 0");
    }
  }
  return c;
}

DesignScores ScoreDesign(Method method, const CalibrationModel& truth,
                         const Design& design, const DesignScoreOptions& options) {
  // ComputeCrlb validates the design and the truth.
  return ScoreBound(ComputeCrlb(method, truth, design), design.K, options);
}

DesignScores ScoreBound(const Crlb& crlb, double K, const DesignScoreOptions& options) {
  DesignScores s;
  s.rank = crlb.rank;
  s.estimated = crlb.estimated;
  s.observable = crlb.observable;
  for (int j = 0; j < kNumParams; ++j) {
    if (s.estimated[j] && !s.observable[j]) s.unobservable.push_back(ParamName(j));
  }
  s.crlb_std = crlb.std;
  s.parameter_scales = ResolveParameterScales(options, K);
  const auto C = s.parameter_scales.asDiagonal();
  s.scaled_fisher = C * crlb.fisher * C;  // J_s = C J C [Kay1993, Sec. 3.8]
  if (s.rank > 0 && static_cast<std::size_t>(s.rank) == s.estimated.count()) {
    s.criteria = CriteriaOf(Restrict(s.scaled_fisher, ParamIndices(s.estimated)));
  }
  return s;
}

}  // namespace mpcal::estimators
