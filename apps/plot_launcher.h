#pragma once
/// @file
/// Finds the plot scripts and runs one as a child process with an argument vector (no shell:
/// an output folder named `x';touch pwned;'` is one argument like any other).

#include <string>
#include <vector>

namespace caisson::app {

/// The folder of the plot scripts: share/caisson-sim/scripts of the installation this program
/// runs from (found from the program's own path, /proc/self/exe), else the source tree's
/// apps/scripts (a program in the build tree).  Empty if neither exists.
std::string plot_scripts_dir();

/// The Python interpreter of the plot scripts: $CAISSON_SIM_PYTHON if set, else the one chosen
/// at configure time (CMake's CAISSON_PYTHON, /usr/bin/python3: Debian's, with matplotlib) if
/// it exists, else python3 from PATH.
std::string python_interpreter();

/// Runs `python_interpreter() script args...` as a child process (posix_spawn, argument
/// vector) and waits for it.  Returns its exit status (128 + N for signal N), or -1 when it
/// could not be started (`error` says why).
int run_python_script(const std::string& script, const std::vector<std::string>& args,
                      std::string& error);

} // namespace caisson::app
