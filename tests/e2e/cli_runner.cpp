#include "cli_runner.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/wait.h>

#include "support/test_data.hpp"

namespace lvo::test {

namespace {
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> data_lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out.push_back(line);
  return out;
}

CliResult run_lvo(const std::vector<std::string>& args, const std::string& env) {
  TempDir capture("lvo_cli");
  const std::string out_path = (capture.path() / "out").string(), err_path = (capture.path() / "err").string();
  std::string cmd = env.empty() ? "" : env + " ";
  cmd += quote(lvo_executable().string());
  for (const std::string& a : args) cmd += " " + quote(a);
  cmd += " > " + quote(out_path) + " 2> " + quote(err_path) + " < /dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out_path);
  r.err = read_text(err_path);
  return r;
}

}  // namespace lvo::test
