// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <sstream>
#include <string>

namespace nbv {

// The one way an options struct's Check(std::string* error) reports a broken rule:
//   "<Options>::<fields> = <values>; violated: <rule>", e.g.
//   "RenderOptions::z_near_m, z_far_m = 0.1, 0.05; violated: 0 < z_near_m < z_far_m".
// Only the first violation is kept. Nested structs are checked first, by their own Check. A Check
// reads
//   OptionsCheck check("RenderOptions", error);
//   check.Require(z_near_m > 0 && z_far_m > z_near_m, "z_near_m, z_far_m", "0 < z_near_m <
//   z_far_m",
//                 z_near_m, z_far_m);
//   return check.ok();
class OptionsCheck {
 public:
  OptionsCheck(std::string options, std::string* error)
      : options_(std::move(options)), error_(error) {}

  template <typename... Values>
  OptionsCheck& Require(bool holds,
                        const std::string& fields,
                        const std::string& rule,
                        const Values&... values) {
    if (holds || !ok_) return *this;
    ok_ = false;
    std::ostringstream message;
    message << options_ << "::" << fields << " = ";
    const char* separator = "";
    ((message << separator << values, separator = ", "), ...);
    message << "; violated: " << rule;
    *error_ = message.str();
    return *this;
  }
  bool ok() const { return ok_; }

 private:
  std::string options_;
  std::string* error_;
  bool ok_ = true;
};

}  // namespace nbv
