// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Reading a JSON file made by mpcal (checkpoint.json, a shard's header): every field
// checked, with a message naming the file, the field and what it must be.

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "estimators/base/config_error.h"

namespace mpcal {

struct JsonReader {
  using json = nlohmann::json;
  // 2^53: beyond any run (a point's trials are < 2^32), and every sum of the counts
  // of a file stays far from overflow.
  static constexpr std::int64_t kMaxCount = std::int64_t{1} << 53;

  std::string subject;  // "checkpoint 'path'"
  std::string hint;     // appended to every message: " (remove it to start afresh)"

  [[noreturn]] void Fail(const std::string& what) const {
    throw ConfigError(subject + " is invalid: " + what + hint);
  }
  const json& At(const json& j, const char* key) const {
    if (!j.is_object() || !j.contains(key)) Fail(std::string("no field '") + key + "'");
    return j.at(key);
  }
  // An integer in [min, max]; an unsigned JSON integer above max is refused before
  // any cast wraps it.
  std::int64_t Count(const json& j, const char* what, std::int64_t min = 0,
                     std::int64_t max = kMaxCount) const {
    const bool in_range = j.is_number_integer() &&
                          !(j.is_number_unsigned() &&
                            j.get<std::uint64_t>() > static_cast<std::uint64_t>(max)) &&
                          j.get<std::int64_t>() >= min && j.get<std::int64_t>() <= max;
    if (!in_range) {
      Fail(std::string(what) + " must be an integer in [" + std::to_string(min) + ", " +
           std::to_string(max) + "]");
    }
    return j.get<std::int64_t>();
  }
  double Finite(const json& j, const char* what) const {
    if (!j.is_number() || !std::isfinite(j.get<double>())) {
      Fail(std::string(what) + " must be a finite number");
    }
    return j.get<double>();
  }
  std::string Text(const json& j, const char* what) const {
    if (!j.is_string()) Fail(std::string(what) + " must be a string");
    return j.get<std::string>();
  }
  bool Flag(const json& j, const char* what) const {
    if (!j.is_boolean()) Fail(std::string(what) + " must be true or false");
    return j.get<bool>();
  }
};

}  // namespace mpcal
