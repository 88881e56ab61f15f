// Checks that turn a numerical failure into a NumericalError naming where and why.
#pragma once

#include <cmath>
#include <string>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem {

// Throws NumericalError("<where>: <what> is <value> (not finite)") unless value is finite.
inline void check_finite(double value, const std::string& what, const std::string& where) {
  if (!std::isfinite(value))
    throw NumericalError(cat(where, ": ", what, " is ", value, " (not finite)"));
}

// Internal invariant: a failure here is a bug in idem, not a user error.
#define IDEM_ASSERT(cond)                                                                     \
  do {                                                                                        \
    if (!(cond))                                                                              \
      throw ::idem::Error(::idem::ExitCode::kNumerical,                                       \
                          ::idem::cat("internal error: ", #cond, " failed at ", __FILE__, ":", \
                                      __LINE__));                                             \
  } while (0)

}  // namespace idem
