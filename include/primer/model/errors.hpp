#pragma once
// Error types of primer. Every failure that a caller can cause (bad files, bad states,
// singular matrices) is reported as one of these, with a message naming the cause.
#include <stdexcept>
#include <string>

namespace primer {

/// Base class of every exception primer throws.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A URDF or gait file that cannot be turned into a model: the message names the file and element.
struct ModelError : Error {
  using Error::Error;
};

/// A numerical input that cannot be used (NaN, Inf, wrong size).
struct InputError : Error {
  using Error::Error;
};

}  // namespace primer
