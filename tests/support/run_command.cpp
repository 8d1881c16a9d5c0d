#include "run_command.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>

namespace sonopath::test {

CommandResult runCommand(const std::string& command) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  CommandResult r;
  std::array<char, 4096> buf{};
  while (pipe && std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  r.code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

CommandResult runBinary(const std::string& binary, const std::string& args) {
  if (binary.empty()) return {-1, "pass the path of the sonopath binary as the first argument"};
  return runCommand(binary + " " + args);
}

}  // namespace sonopath::test
