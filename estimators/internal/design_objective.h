// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Internal to the design searches (design_search.cc, design_subset.cc): the scaled
// information of one position, the objective phi with its matrix gradient, the
// reachable cap, validation and the result. Not part of the library's interface.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "estimators/bound/crlb.h"
#include "estimators/design/design_search.h"

namespace mpcal::estimators::design_internal {

// Throws std::invalid_argument naming the field of a bad problem or options.
void Validate(const DesignProblem& problem, const DesignSearchOptions& options);
// Throws std::invalid_argument "field = value must be constraint" unless ok.
void Require(bool ok, const std::string& field, double value, const char* constraint);
// Throws std::invalid_argument naming the field unless u is finite and
// | |u| - 1 | <= 1e-6 (the tolerance of Design's directions).
void RequireUnit(const Eigen::Vector3d& u, const std::string& field);

// The scaled information C J_i C of one position at problem.truth: for the norm
// methods the solver's row of the position (NormRowAtInput, the rank-one term of
// FisherGaussHelmertNorm), for MSPM FisherKnownOrientation of a one-direction design.
class TermModel {
 public:
  explicit TermModel(const DesignProblem& problem);
  ParamMatrix operator()(const Eigen::Vector3d& u);
  // <G, C J_i C> = sum_jk G_jk (C J_i C)_jk, for the gradient: w (C a)^T G (C a) for
  // the norm methods' rank-one term, without forming it.
  double Inner(const Eigen::Vector3d& u, const ParamMatrix& G);

 private:
  double Variance() const;  // sigma^2 / N of a position

  Method method_;
  CalibrationModel truth_;
  Eigen::Matrix3d t_inverse_;  // T^-1 of the truth
  Design design_;              // one direction, overwritten per call (no allocation)
  ParamVector scales_;
};

// phi of design_search.h and its matrix gradient G = dphi/dJ_s, M = J_s + r I
// [Pukelsheim2006, Ch. 7: d trace(M^-1) = -trace(M^-1 dM M^-1),
// d ln det M = trace(M^-1 dM)]:
//   A: phi = ln(trace(M^-1) / p),  G = -M^-2 / trace(M^-1)
//   D: phi = -ln det M,            G = -M^-1
class Objective {
 public:
  Objective(DesignCriterion criterion, double ridge);
  double Value(const ParamMatrix& J) const;
  ParamMatrix Gradient(const ParamMatrix& J) const;
  // How many times Value was called (a search's count of evaluated designs).
  std::int64_t evaluations() const { return evaluations_; }

 private:
  DesignCriterion criterion_;
  double ridge_;
  mutable std::int64_t evaluations_ = 0;
};

// The ridge r = 1e-9 trace(J) / p of a reference information J.
double RidgeOf(const ParamMatrix& J);

// The reachable cap u_z >= cos(max tilt); the sphere when no tilt (or 180 deg).
class Cap {
 public:
  explicit Cap(const std::optional<double>& max_tilt_deg);
  // u_z >= cos - 1e-9 (for given candidates, which are unit only within 1e-6).
  bool Contains(const Eigen::Vector3d& u) const;
  // The nearest point of the cap: u itself, or the rim point of u's azimuth
  // (azimuth 0 for u = -z).
  Eigen::Vector3d Project(const Eigen::Vector3d& u) const;
  // The descent direction -r at u without its outward part when u is on the rim.
  // There the inward normal in the tangent plane is t = z - u_z u, and a step with
  // (-r).t < 0 would only be projected back; this keeps rim points from dominating
  // the step length. Returns the (ascent) gradient with that part removed.
  Eigen::Vector3d Feasible(const Eigen::Vector3d& u, const Eigen::Vector3d& r) const;
  // The point at area fraction f in [0, 1) and azimuth phi: z = 1 - (1 - cos) f is
  // uniform in area (Archimedes' hat-box theorem).
  Eigen::Vector3d At(double f, double phi) const;

 private:
  double cos_;
  double sin_;
};

// Uniform in [0, 1) from the top 53 bits of the engine (no std distribution).
double Uniform(std::mt19937_64& engine);

// The result for the best set: its ScoreDesign at problem.truth and the criterion.
DesignSearchResult Finish(const DesignProblem& problem,
                          std::vector<Eigen::Vector3d> directions, int best_start,
                          int iterations, std::int64_t evaluations);

}  // namespace mpcal::estimators::design_internal
