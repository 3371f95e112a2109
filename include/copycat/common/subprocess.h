// Running a helper program without a shell: the arguments go to the program as they are
// (no quoting, no expansion), so a path with quotes, spaces, `$()` or a newline is just a path.
#pragma once

#include <string>
#include <vector>

namespace copycat {

// Starts argv[0] (searched on PATH unless it holds a '/') with argv, its stdout sent to this
// process's stderr (machine-readable stdout stays clean), and waits for it. Returns its exit
// status, 128 + the signal if it was killed, or -1 if it could not be started.
int RunProcess(const std::vector<std::string>& argv);

// As RunProcess, but the program's stdout is captured into `*output` (its stderr still goes to
// this process's stderr).
int RunProcessCapture(const std::vector<std::string>& argv, std::string* output);

// The command as one line for messages, each argument quoted for a POSIX shell.
std::string QuoteCommand(const std::vector<std::string>& argv);

}  // namespace copycat
