#pragma once

#include <string>

#include "core/error.h"

namespace yardstick {

// A bad value in an options struct (COLMAP-style Check()): bad input that names the struct's
// field, so each front end can say it in its own words — the CLI prints the flag the user typed
// (app/option_flags.h). what() reads "FIELD PROBLEM", e.g. "image_size = 10: must lie in ...".
class OptionError : public InputError {
 public:
  OptionError(const std::string& field, const std::string& problem)
      : InputError(field + " " + problem), field_(field), problem_(problem) {}
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string field_;
  std::string problem_;
};

}  // namespace yardstick
