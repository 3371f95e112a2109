// Running a helper program without a shell: the arguments go to the program as they are
// (no quoting, no expansion), so a path with quotes, spaces, `$()` or a newline is just a path.
#pragma once

#include <cstddef>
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

// A program started with a pipe on its stdin (e.g. ffmpeg reading raw frames). Its stdout
// goes to this process's stderr. While one exists, SIGPIPE is ignored process-wide, so a
// program that exits early makes Write() return false instead of killing this process.
class PipeToProcess {
 public:
  // Throws InvalidArgument naming the program when it cannot be started.
  explicit PipeToProcess(const std::vector<std::string>& argv);
  ~PipeToProcess();  // closes the pipe and waits, ignoring the status
  PipeToProcess(const PipeToProcess&) = delete;
  PipeToProcess& operator=(const PipeToProcess&) = delete;

  // Writes all n bytes; false once the program has stopped reading.
  bool Write(const void* data, size_t n);
  // Closes the pipe and waits: the exit status as RunProcess reports it.
  int Finish();

 private:
  int fd_ = -1;
  int pid_ = -1;
};

// The command as one line for messages, each argument quoted for a POSIX shell.
std::string QuoteCommand(const std::vector<std::string>& argv);

}  // namespace copycat
