#include "copycat/common/subprocess.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

#include "copycat/common/check.h"

extern char** environ;

namespace copycat {

namespace {

int WaitStatus(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// Spawns argv with its stdout on `stdout_fd` and waits; with `output`, reads `read_fd` (the
// pipe's other end) to EOF first.
int Spawn(const std::vector<std::string>& argv, int stdout_fd, int read_fd, std::string* output) {
  if (argv.empty()) return -1;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, stdout_fd, STDOUT_FILENO);
  if (read_fd >= 0) posix_spawn_file_actions_addclose(&actions, read_fd);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (read_fd >= 0) {
    ::close(stdout_fd);
    char buffer[4096];
    for (ssize_t n; rc == 0 && (n = ::read(read_fd, buffer, sizeof(buffer))) != 0;) {
      if (n > 0) output->append(buffer, static_cast<size_t>(n));
      if (n < 0 && errno != EINTR) break;
    }
    ::close(read_fd);
  }
  if (rc != 0) return -1;
  return WaitStatus(pid);
}

}  // namespace

int RunProcess(const std::vector<std::string>& argv) { return Spawn(argv, STDERR_FILENO, -1, nullptr); }

int RunProcessCapture(const std::vector<std::string>& argv, std::string* output) {
  output->clear();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return -1;
  return Spawn(argv, fds[1], fds[0], output);
}

PipeToProcess::PipeToProcess(const std::vector<std::string>& argv) {
  COPYCAT_CHECK_ARG(!argv.empty(), "PipeToProcess: no program given");
  std::signal(SIGPIPE, SIG_IGN);
  int fds[2];
  COPYCAT_CHECK_ARG(::pipe2(fds, O_CLOEXEC) == 0, "cannot make a pipe for ", QuoteCommand(argv));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    throw InvalidArgument(StrCat("cannot start '", argv[0], "' (", std::strerror(rc), "); is it installed?"));
  }
  fd_ = fds[1];
  pid_ = pid;
}

PipeToProcess::~PipeToProcess() {
  if (pid_ >= 0) Finish();
}

bool PipeToProcess::Write(const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0 && fd_ >= 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;  // EPIPE: the program exited
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return n == 0;
}

int PipeToProcess::Finish() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (pid_ < 0) return -1;
  const int status = WaitStatus(pid_);
  pid_ = -1;
  return status;
}

std::string QuoteCommand(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    out += '\'';
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

}  // namespace copycat
