#pragma once
// A whole output file, written so that a failure leaves nothing half-written: a regular file (or a new one)
// goes to a temporary name beside it (.part-NAME) and is renamed over it once written and closed; anything
// else that exists (a device such as /dev/null) gets the finished bytes in place. Every write and the close
// are checked (a full disk shows only at the close): an InputError names the path.

#include <functional>
#include <string>

namespace sonopath::perception {

// `what` names the file's role in the message ("trajectory file").
void writeOutputFile(const std::string& path, const std::string& text, const std::string& what);

// The same for a file another library writes (a picture, a point cloud): `write(p)` writes the whole file at
// p and says whether it succeeded. The temporary name keeps the extension (.part-NAME beside the file), since
// such writers choose the format by it.
void writeOutputFile(const std::string& path, const std::string& what,
                     const std::function<bool(const std::string&)>& write);

}  // namespace sonopath::perception
