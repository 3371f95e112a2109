#include "copycat/common/subprocess.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

extern char** environ;

namespace copycat {

namespace {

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
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

int RunProcess(const std::vector<std::string>& argv) { return Spawn(argv, STDERR_FILENO, -1, nullptr); }

int RunProcessCapture(const std::vector<std::string>& argv, std::string* output) {
  output->clear();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return -1;
  return Spawn(argv, fds[1], fds[0], output);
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
