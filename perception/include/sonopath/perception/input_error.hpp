#pragma once

#include <stdexcept>

namespace sonopath::perception {

// Bad recording input: the message names the file, the field and what is wrong. The CLI maps it to exit
// code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sonopath::perception
