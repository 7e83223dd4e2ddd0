// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A rule of a study broken at one key: what Apply and Validate throw (study_patch.h,
// study_config.h). Its message names the key and the value as the study holds it,
//
//   key 'accelerometer.scale_factor[1]': value '0.7' must be within (-0.5, 0.5)
//
// and a reader of a study file renders it again at the key's place in the file, with
// the value as written there ("test.yaml:12: key ...", study_yaml.cc).

#include <string>
#include <utility>

#include "estimators/base/config_error.h"

namespace mpcal::experiments {

class KeyError : public ConfigError {
 public:
  // Where the message belongs, and what it says (the three forms of
  // config_yaml::Field): kValue "key 'P': value 'V' <message>" at the value;
  // kKey "key 'P': <message>" at the key (a section, an absent key); kRaw the message
  // alone, at the key.
  enum class Place { kValue, kKey, kRaw };

  KeyError(std::string path, Place place, std::string message,
           std::string value_text = "")
      : ConfigError(Render(path, place, message, value_text)),
        path_(std::move(path)),
        place_(place),
        message_(std::move(message)) {}

  const std::string& path() const { return path_; }  // "gyroscope.bias_dps[2]"
  Place place() const { return place_; }
  const std::string& message() const { return message_; }  // without key or value

 private:
  static std::string Render(const std::string& path, Place place,
                            const std::string& message, const std::string& value) {
    switch (place) {
      case Place::kValue:
        return "key '" + path + "': value '" + value + "' " + message;
      case Place::kKey:
        return "key '" + path + "': " + message;
      case Place::kRaw:
        break;
    }
    return message;
  }

  std::string path_;
  Place place_;
  std::string message_;
};

}  // namespace mpcal::experiments
