// SPDX-License-Identifier: BSD-3-Clause
// The result of a fit: its status names and the failed estimate (estimate.h).
#include "estimators/model/estimate.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace mpcal::estimators::testing {
namespace {

TEST(StatusName, NamesEveryStatus) {
  EXPECT_EQ(StatusName(Status::kConverged), "converged");
  EXPECT_EQ(StatusName(Status::kMaxIterations), "max_iterations");
  EXPECT_EQ(StatusName(Status::kSingularDesign), "singular_design");
  EXPECT_EQ(StatusName(Status::kDiverged), "diverged");
  EXPECT_EQ(StatusName(Status::kInvalidInput), "invalid_input");
}

// kNumStatuses counts the enumerators 0 .. kNumStatuses - 1 (reports index their
// failure counts by it): each has its own name.
TEST(StatusName, KNumStatusesCoversDistinctNames) {
  std::set<std::string> names;
  for (int k = 0; k < kNumStatuses; ++k) {
    const std::string name(StatusName(static_cast<Status>(k)));
    EXPECT_NE(name, "unknown") << k;
    names.insert(name);
  }
  EXPECT_EQ(static_cast<int>(names.size()), kNumStatuses);
  EXPECT_EQ(static_cast<int>(Status::kInvalidInput), kNumStatuses - 1);
}

TEST(FailedEstimate, CarriesStatusAndMessageAndNothingElse) {
  const Estimate e = FailedEstimate(Status::kSingularDesign, "coplanar positions");
  EXPECT_EQ(e.status, Status::kSingularDesign);
  EXPECT_EQ(e.message, "coplanar positions");
  EXPECT_FALSE(e.ok());
  EXPECT_EQ(e.xi, ParamVector::Zero());
  EXPECT_EQ(e.covariance, ParamMatrix::Zero());
  EXPECT_TRUE(e.estimated.none());
  EXPECT_EQ(e.iterations, 0);
  EXPECT_EQ(e.final_correction, 0.0);
}

TEST(Estimate, OkOnlyWhenConverged) {
  for (int k = 0; k < kNumStatuses; ++k) {
    Estimate e;
    e.status = static_cast<Status>(k);
    EXPECT_EQ(e.ok(), e.status == Status::kConverged) << StatusName(e.status);
  }
  EXPECT_FALSE(Estimate{}.ok());  // a default Estimate is not a result
}

}  // namespace
}  // namespace mpcal::estimators::testing
