#pragma once
// A whole input file read, checked: missing, a directory, unreadable or failing while read, it is an
// InputError naming the path (an ifstream opens a directory and fails only when read, with the standard
// library's "basic_filebuf::underflow" as the only word).

#include <string>

namespace sonopath::perception {

// `what` names the file's role in the message ("body-tracking file").
std::string readInputFile(const std::string& path, const std::string& what);

}  // namespace sonopath::perception
