#pragma once
// A whole output file, written so that a failure leaves nothing half-written: a regular file (or a new one)
// goes to a temporary name beside it and is renamed over it once written and closed; anything else that
// exists (a device such as /dev/null) is written in place. Every write and the close are checked (a full
// disk shows only at the close): an InputError names the path.

#include <string>

namespace sonopath::perception {

// `what` names the file's role in the message ("trajectory file").
void writeOutputFile(const std::string& path, const std::string& text, const std::string& what);

}  // namespace sonopath::perception
