// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/activity.h"

#include <gtest/gtest.h>

#include <new>
#include <stdexcept>

namespace mpcal::experiments {
namespace {

void Allocate() { throw std::bad_alloc(); }

TEST(Activity, AnExceptionRecordsEveryActivityItLeftInnermostFirst) {
  try {
    const Activity outer("running study 'big'");
    {
      const Activity done("reading the study file 'big.yaml'");  // left normally
    }
    const Activity inner("computing the bound (positions: fibonacci:1000000)");
    Allocate();
  } catch (const std::bad_alloc&) {
    EXPECT_EQ(TakeFailedActivities(),
              "computing the bound (positions: fibonacci:1000000), in running study "
              "'big'");
  }
  EXPECT_EQ(TakeFailedActivities(), "") << "taking the record clears it";
}

TEST(Activity, ActivitiesLeftWithoutAnExceptionRecordNothing) {
  { const Activity a("writing the results"); }
  EXPECT_EQ(TakeFailedActivities(), "");
}

TEST(Activity, AnActivityOpenedWhileAnotherExceptionIsInFlightRecordsOnlyItsOwn) {
  // A destructor that opens and leaves an activity while an exception unwinds past
  // it: the inner activity ends normally (no new exception), so only the outer,
  // which the exception left, is recorded.
  struct Cleanup {
    ~Cleanup() { const Activity a("cleaning up"); }
  };
  try {
    const Activity outer("running");
    const Cleanup cleanup;
    throw std::runtime_error("boom");
  } catch (const std::runtime_error&) {
    EXPECT_EQ(TakeFailedActivities(), "running");
  }
}

}  // namespace
}  // namespace mpcal::experiments
