#include "apps/plot_launcher.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

extern char** environ;

#ifndef CAISSON_SCRIPTS_DIR
#define CAISSON_SCRIPTS_DIR "apps/scripts"
#endif
#ifndef CAISSON_SCRIPTS_FROM_BIN
#define CAISSON_SCRIPTS_FROM_BIN "../share/caisson-sim/scripts"
#endif
#ifndef CAISSON_PYTHON
#define CAISSON_PYTHON "/usr/bin/python3"
#endif

namespace caisson::app {

namespace fs = std::filesystem;

std::string plot_scripts_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = (exe.parent_path() / CAISSON_SCRIPTS_FROM_BIN).lexically_normal();
    if (fs::is_directory(installed, ec))
      return installed.string();
  }
  if (fs::is_directory(CAISSON_SCRIPTS_DIR, ec))
    return CAISSON_SCRIPTS_DIR;
  return "";
}

std::string python_interpreter() {
  if (const char* env = std::getenv("CAISSON_SIM_PYTHON"); env && *env)
    return env;
  std::error_code ec;
  if (fs::exists(CAISSON_PYTHON, ec))
    return CAISSON_PYTHON;
  return "python3";
}

int run_python_script(const std::string& script, const std::vector<std::string>& args,
                      std::string& error) {
  const std::string python = python_interpreter();
  std::vector<std::string> words = {python, script};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words)
    argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  // posix_spawnp: a name without '/' is looked up in PATH, a path is used as it is
  const int rc = posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (rc != 0) {
    error = "cannot start " + python + ": " + std::strerror(rc);
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      error = "waiting for " + python + ": " + std::strerror(errno);
      return -1;
    }
  }
  if (WIFEXITED(status))
    return WEXITSTATUS(status);
  if (WIFSIGNALED(status))
    return 128 + WTERMSIG(status);
  return -1;
}

} // namespace caisson::app
