#pragma once
// Runs a shell command for the CLI tests: exit code and everything it printed (stdout and stderr).

#include <string>

namespace sonopath::test {

struct CommandResult {
  int code = -1;  // −1 when the command did not exit normally
  std::string output;
};

CommandResult runCommand(const std::string& command);
// `binary args` (the sonopath binary the test was given); without a binary, code −1 and a message saying so.
CommandResult runBinary(const std::string& binary, const std::string& args);

}  // namespace sonopath::test
