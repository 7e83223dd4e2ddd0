// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What a command was doing when an exception without context of its own left it
// (std::bad_alloc, a library's std::runtime_error): each phase of a command opens an
// Activity naming what it does and with which key or file; an exception that unwinds
// through it records that text, and main prints
//
//   mpcal: error: out of memory while making the position set 'fibonacci:1000000'
//   (key positions), in reading the study file 'big.yaml': ...
//
// The record is per thread: a worker's exception is rethrown on the thread that
// opened the phase, and that thread's activities are the ones printed. ConfigError
// carries its own context; main discards the record for it.

#include <string>

namespace mpcal {

class Activity {
 public:
  // description: a gerund phrase, "reading the study file 'x.yaml'".
  explicit Activity(std::string description);
  ~Activity();  // records description_ if an exception is unwinding through it
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;

 private:
  std::string description_;
  int uncaught_at_start_;
};

// The activities the last exception left on this thread, innermost first, joined by
// ", in " ("" when none), and clears the record.
std::string TakeFailedActivities();

}  // namespace mpcal
