/// \file
/// Error types of dlap. Every input or resource problem the package recognises is
/// reported by throwing one of these; the `dlap` tool maps them to exit codes
/// (see doc/errors.md).
#ifndef DLAP_ERRORS_H
#define DLAP_ERRORS_H

#include <cstdio>
#include <stdexcept>
#include <string>

namespace dlap {

/// Base of all dlap errors.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad user input: malformed or truncated file, invalid parameter (h <= 0, NaN, ...),
/// open mesh, empty shape. `dlap` exits with code 2.
class Input_error : public Error {
 public:
  using Error::Error;
};

/// A request that would need more memory than allowed. `dlap` exits with code 3.
class Resource_error : public Error {
 public:
  using Error::Error;
};

/// A number as messages print it: "%g" (0.1, 2.5e-05, 1e+300), not std::to_string's fixed
/// six decimals ("0.000025" or "0.000000").
inline std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

}  // namespace dlap

#endif
