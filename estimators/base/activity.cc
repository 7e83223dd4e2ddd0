// SPDX-License-Identifier: BSD-3-Clause
#include "estimators/base/activity.h"

#include <exception>
#include <utility>
#include <vector>

namespace mpcal {
namespace {

// Innermost first: the innermost Activity is destroyed first while unwinding.
thread_local std::vector<std::string> g_failed;

}  // namespace

Activity::Activity(std::string description)
    : description_(std::move(description)),
      uncaught_at_start_(std::uncaught_exceptions()) {}

Activity::~Activity() {
  if (std::uncaught_exceptions() <= uncaught_at_start_) return;
  try {
    g_failed.push_back(std::move(description_));
  } catch (...) {  // out of memory for the record itself: the message goes without it
  }
}

std::string TakeFailedActivities() {
  std::string text;
  for (const std::string& a : g_failed) text += (text.empty() ? "" : ", in ") + a;
  g_failed.clear();
  return text;
}

}  // namespace mpcal
