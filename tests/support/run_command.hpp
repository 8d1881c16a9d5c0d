#pragma once
// Runs a shell command for the CLI tests: exit code and everything it printed (stdout and stderr).

#include <string>

namespace sonopath::test {

struct CommandResult {
  int code = -1;  // −1 when the command did not exit normally
  std::string output;
};

CommandResult runCommand(const std::string& command);

}  // namespace sonopath::test
