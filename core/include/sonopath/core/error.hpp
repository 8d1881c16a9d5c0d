#pragma once
// The errors sonopath reports to its user, under one base so that a program handles them in one place (the
// CLI: a message and exit code 2; anything else is an internal error, exit 1). Thrown at set-up and I/O
// boundaries only; the real-time path returns status values. Each message names the file or option, the
// field and the offending value.

#include <stdexcept>

namespace sonopath {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  // What the message is about, as the CLI introduces it ("error", "config error", ...).
  virtual const char* kind() const noexcept = 0;
};

// A file or stream that cannot be read or written as what it claims to be.
class InputError : public Error {
 public:
  using Error::Error;
  const char* kind() const noexcept override { return "error"; }
};

// A configuration value (a config file, a --set override, a robot description) that is missing, of the wrong
// type or out of its range.
class ConfigError : public Error {
 public:
  using Error::Error;
  const char* kind() const noexcept override { return "config error"; }
};

// A command, option or name used as it cannot be: an unknown option or scenario, a missing argument.
class UsageError : public Error {
 public:
  using Error::Error;
  const char* kind() const noexcept override { return "usage error"; }
};

}  // namespace sonopath
