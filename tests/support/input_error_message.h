#pragma once

#include <functional>
#include <string>

#include "core/error.h"

namespace yardstick {

// What `f` says as bad input: the InputError's message, or "(no InputError)" when it throws
// nothing (any other exception escapes, failing the test).
inline std::string InputErrorMessage(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace yardstick
