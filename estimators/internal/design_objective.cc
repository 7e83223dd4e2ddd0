// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/internal/design_objective.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/internal/norm_positions.h"
#include "estimators/model/unit_vector.h"

namespace mpcal::estimators::design_internal {
namespace {

constexpr double kRidge = 1e-9;         // r = kRidge trace(J_0) / p (design_search.h)
constexpr double kCapTolerance = 1e-9;  // Contains: u_z >= cos - this

Eigen::LLT<ParamMatrix> Factor(const ParamMatrix& J, double ridge) {
  Eigen::LLT<ParamMatrix> llt(J + ridge * ParamMatrix::Identity());
  if (llt.info() != Eigen::Success) {
    throw std::logic_error("design search: ridge-regularised information not positive");
  }
  return llt;
}

}  // namespace

void Require(bool ok, const std::string& field, double value, const char* constraint) {
  if (!ok)
    throw std::invalid_argument(field + " = " + NumberText(value) + " must be " +
                                constraint);
}

void RequireUnit(const Eigen::Vector3d& u, const std::string& field) {
  if (!IsUnitVector(u)) {
    throw std::invalid_argument(field + " = " + VectorText(u) +
                                " must be a finite unit vector (| |u| - 1 | <= " +
                                NumberText(kUnitVectorTolerance) + ")");
  }
}

void Validate(const DesignProblem& p, const DesignSearchOptions& o) {
  if (p.method == Method::kSixPosition) {
    throw std::invalid_argument(
        "DesignProblem.method = spm: SPM's design is fixed (the six faces); "
        "search for mspm or mpm");
  }
  Require(p.count >= 1, "DesignProblem.count", p.count, ">= 1");
  Require(std::isfinite(p.K) && p.K > 0.0, "DesignProblem.K", p.K, "finite and > 0");
  Require(std::isfinite(p.sigma) && p.sigma > 0.0, "DesignProblem.sigma", p.sigma,
          "finite and > 0");
  Require(p.samples_per_position >= 1, "DesignProblem.samples_per_position",
          p.samples_per_position, ">= 1");
  if (p.max_tilt_deg) {
    const double t = *p.max_tilt_deg;
    Require(std::isfinite(t) && t > 0.0 && t <= 180.0, "DesignProblem.max_tilt_deg", t,
            "in (0, 180]");
  }
  Require(o.starts >= 1, "DesignSearchOptions.starts", o.starts, ">= 1");
  Require(o.max_iterations >= 1, "DesignSearchOptions.max_iterations", o.max_iterations,
          ">= 1");
  Require(std::isfinite(o.tolerance) && o.tolerance > 0.0,
          "DesignSearchOptions.tolerance", o.tolerance, "finite and > 0");
}

TermModel::TermModel(const DesignProblem& p)
    : method_(p.method),
      truth_(p.truth),
      t_inverse_(p.truth.InverseJacobianObservation()),
      design_{{Eigen::Vector3d::UnitZ()}, p.K, p.sigma, p.samples_per_position},
      scales_(ResolveParameterScales(p.scoring, p.K)) {}

ParamMatrix TermModel::operator()(const Eigen::Vector3d& u) {
  if (method_ == Method::kNorm) {
    const NormRow row = NormRowAtInput(t_inverse_, design_.K * u, Variance());
    const ParamRow a = row.a.cwiseProduct(scales_.transpose());  // C a
    return row.weight * a.transpose() * a;                       // J_s = C J C
  }
  design_.directions[0] = u;
  const ParamMatrix J = FisherKnownOrientation(truth_, design_);
  return scales_.asDiagonal() * J * scales_.asDiagonal();
}

double TermModel::Inner(const Eigen::Vector3d& u, const ParamMatrix& G) {
  if (method_ != Method::kNorm) return G.cwiseProduct((*this)(u)).sum();
  const NormRow row = NormRowAtInput(t_inverse_, design_.K * u, Variance());
  const ParamRow a = row.a.cwiseProduct(scales_.transpose());
  return row.weight * (a * G * a.transpose())(0, 0);
}

double TermModel::Variance() const {
  return design_.sigma * design_.sigma / design_.samples_per_position;
}

Objective::Objective(DesignCriterion criterion, double ridge)
    : criterion_(criterion), ridge_(ridge) {}

double Objective::Value(const ParamMatrix& J) const {
  ++evaluations_;
  const Eigen::LLT<ParamMatrix> llt = Factor(J, ridge_);
  if (criterion_ == DesignCriterion::kD) {
    return -2.0 * llt.matrixLLT().diagonal().array().log().sum();  // -ln det M
  }
  const ParamMatrix inverse = llt.solve(ParamMatrix::Identity());
  return std::log(inverse.trace() / kNumParams);  // ln(trace(M^-1) / p)
}

ParamMatrix Objective::Gradient(const ParamMatrix& J) const {
  const ParamMatrix inverse = Factor(J, ridge_).solve(ParamMatrix::Identity());
  if (criterion_ == DesignCriterion::kD) return -inverse;
  return -(inverse * inverse) / inverse.trace();
}

double RidgeOf(const ParamMatrix& J) { return kRidge * J.trace() / kNumParams; }

Cap::Cap(const std::optional<double>& max_tilt_deg)
    : cos_(max_tilt_deg ? std::cos(DegToRad(*max_tilt_deg)) : -1.0),
      sin_(std::sqrt(std::max(0.0, 1.0 - cos_ * cos_))) {}

bool Cap::Contains(const Eigen::Vector3d& u) const {
  return u.z() >= cos_ - kCapTolerance;
}

Eigen::Vector3d Cap::Project(const Eigen::Vector3d& u) const {
  if (u.z() >= cos_) return u;
  Eigen::Vector2d h(u.x(), u.y());
  if (h.norm() == 0.0) h = Eigen::Vector2d::UnitX();
  h.normalize();
  return {sin_ * h.x(), sin_ * h.y(), cos_};
}

Eigen::Vector3d Cap::Feasible(const Eigen::Vector3d& u, const Eigen::Vector3d& r) const {
  if (cos_ <= -1.0 || u.z() > cos_ + kCapTolerance) return r;  // no rim / inside
  const Eigen::Vector3d t = Eigen::Vector3d::UnitZ() - u.z() * u;
  if (t.norm() == 0.0 || r.dot(t) <= 0.0) return r;  // -r points inward
  const Eigen::Vector3d n = t.normalized();
  return r - r.dot(n) * n;
}

Eigen::Vector3d Cap::At(double f, double phi) const {
  const double z = 1.0 - (1.0 - cos_) * f;
  const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {rho * std::cos(phi), rho * std::sin(phi), z};
}

double Uniform(std::mt19937_64& engine) {
  return static_cast<double>(engine() >> 11) * 0x1p-53;
}

DesignSearchResult Finish(const DesignProblem& p, std::vector<Eigen::Vector3d> directions,
                          int best_start, int iterations, std::int64_t evaluations) {
  DesignSearchResult result;
  result.directions = std::move(directions);
  result.scores = ScoreDesign(
      p.method, p.truth, Design{result.directions, p.K, p.sigma, p.samples_per_position},
      p.scoring);
  if (result.scores.criteria) {
    result.criterion = p.criterion == DesignCriterion::kA ? result.scores.criteria->a
                                                          : result.scores.criteria->d;
  }
  result.iterations = iterations;
  result.evaluations = evaluations;
  result.best_start = best_start;
  return result;
}

}  // namespace mpcal::estimators::design_internal
