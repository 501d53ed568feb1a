#include "support/run_process.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

extern char** environ;

namespace threefold {
namespace {

std::runtime_error start_error(const std::string& program, const std::string& what, int error) {
  return std::runtime_error(fmt::format("cannot start {}: {}: {}", program, what, strerror(error)));
}

// Closes the descriptor when it goes out of scope.
struct Descriptor {
  int fd = -1;
  explicit Descriptor(int descriptor) : fd(descriptor) {}
  ~Descriptor() { close_now(); }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  void close_now() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

// posix_spawn's file actions and attributes, destroyed when they go out of scope.
struct SpawnSetup {
  posix_spawn_file_actions_t actions;
  posix_spawnattr_t attributes;
  SpawnSetup() {
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

}  // namespace

std::string ProcessResult::status_text() const {
  if (signal != 0) {
    const char* name = sigabbrev_np(signal);
    return name ? fmt::format("killed by signal {} (SIG{})", signal, name)
                : fmt::format("killed by signal {}", signal);
  }
  return fmt::format("exit status {}", exit_status);
}

std::string command_line_text(const std::vector<std::string>& argv) {
  std::string text;
  for (const std::string& arg : argv) {
    if (!text.empty()) text += ' ';
    text += arg;
  }
  return text;
}

ProcessResult run_process(const std::vector<std::string>& argv) {
  if (argv.empty()) throw std::invalid_argument("run_process: no program given");
  const std::string& program = argv.front();
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);

  // Close-on-exec, so that a child another thread starts meanwhile does not keep the write end
  // open (the read below would never see the end); dup2 in the child clears the flag on 1 and 2.
  int ends[2];
  if (pipe2(ends, O_CLOEXEC) != 0) throw start_error(program, "pipe", errno);
  Descriptor read_end(ends[0]);
  Descriptor write_end(ends[1]);

  SpawnSetup setup;
  posix_spawn_file_actions_addopen(&setup.actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&setup.actions, write_end.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&setup.actions, write_end.fd, STDERR_FILENO);
  // The tool starts with no signal blocked and SIGPIPE at its default, whatever this process's
  // threads have set.
  sigset_t signals;
  sigemptyset(&signals);
  posix_spawnattr_setsigmask(&setup.attributes, &signals);
  sigaddset(&signals, SIGPIPE);
  posix_spawnattr_setsigdefault(&setup.attributes, &signals);
  posix_spawnattr_setflags(&setup.attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);

  pid_t pid = 0;
  const int spawn_error =
      posix_spawnp(&pid, program.c_str(), &setup.actions, &setup.attributes, args.data(), environ);
  if (spawn_error != 0)
    throw std::runtime_error(fmt::format("cannot start {}: {}", program, strerror(spawn_error)));
  write_end.close_now();

  ProcessResult result;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(read_end.fd, buffer, sizeof buffer);
    if (n > 0) {
      result.output.append(buffer, size_t(n));
    } else if (n == 0) {
      break;
    } else if (errno != EINTR) {
      break;  // the pipe broke; the exit status below still tells what happened
    }
  }
  read_end.close_now();

  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      throw std::runtime_error(
          fmt::format("{}: cannot wait for the process: {}", program, strerror(errno)));
  }
  if (WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
    result.exit_status = 128 + result.signal;
  } else if (WIFEXITED(status)) {
    result.exit_status = WEXITSTATUS(status);
  } else {
    result.exit_status = 255;
  }
  return result;
}

void run_tool(const std::string& what, const std::vector<std::string>& argv) {
  ProcessResult result;
  try {
    result = run_process(argv);
  } catch (const std::runtime_error& error) {
    throw std::runtime_error(fmt::format("{} failed: {}", what, error.what()));
  }
  if (result.signal != 0)
    throw std::runtime_error(fmt::format("{} failed ({}):\n{}\n{}", what, result.status_text(),
                                         command_line_text(argv), result.output));
  if (!result.ok())
    throw std::runtime_error(
        fmt::format("{} failed:\n{}\n{}", what, command_line_text(argv), result.output));
}

}  // namespace threefold
