#pragma once
/// @file
/// Error types shared by every layer.  A user can cause an InputError (bad scene file, value out
/// of range, missing file); the program reports its message and exits non-zero before any work.
/// An InstabilityError is raised when a run becomes unstable; its message names the cause.

#include <stdexcept>
#include <string>

namespace caisson {

/// Bad input: an unknown key, a value out of range, a missing file, inconsistent parameters.
class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message)
      : std::runtime_error(message) {}
};

/// A run that went unstable: the message names the criterion, the particle and where it is.
class InstabilityError : public std::runtime_error {
public:
  explicit InstabilityError(const std::string& message)
      : std::runtime_error(message) {}
};

} // namespace caisson
