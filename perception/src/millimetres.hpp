#pragma once
// Lengths in the pipeline's messages: metres inside, "12.3 mm" for people.

#include <sstream>
#include <string>

namespace sonopath::perception {

inline std::string mm(double m) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << m * 1e3 << " mm";
  return s.str();
}

}  // namespace sonopath::perception
