#include "reports/pages/child_process.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace perch {
namespace {

std::string SystemMessage(const std::string& what, int error_number) {
  return what + ": " + std::strerror(error_number);
}

// posix_spawn's file actions, released however RunChild returns.
class SpawnActions {
 public:
  SpawnActions() { ok_ = ::posix_spawn_file_actions_init(&actions_) == 0; }
  ~SpawnActions() {
    if (ok_) ::posix_spawn_file_actions_destroy(&actions_);
  }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
  bool ok() const { return ok_; }
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
  bool ok_ = false;
};

}  // namespace

Status RunChild(const std::vector<std::string>& argv, ChildResult* result) {
  if (argv.empty()) return Status::Internal("RunChild without a program");
  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return Status::Failure(SystemMessage("cannot create a pipe", errno));
  SpawnActions actions;
  if (!actions.ok() || ::posix_spawn_file_actions_addopen(actions.get(), 0, "/dev/null", O_RDONLY, 0) != 0 ||
      ::posix_spawn_file_actions_adddup2(actions.get(), pipe_fds[1], 1) != 0 ||
      ::posix_spawn_file_actions_adddup2(actions.get(), pipe_fds[1], 2) != 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    return Status::Failure("cannot prepare to run " + argv[0]);
  }
  std::vector<char*> args;
  for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = ::posix_spawnp(&pid, argv[0].c_str(), actions.get(), nullptr, args.data(), environ);
  ::close(pipe_fds[1]);
  if (spawned != 0) {
    ::close(pipe_fds[0]);
    return Status::Failure(SystemMessage("cannot run " + argv[0], spawned));
  }
  result->output.clear();
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof(buffer));
    if (n > 0) result->output.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  ::close(pipe_fds[0]);
  int wait_status = 0;
  while (::waitpid(pid, &wait_status, 0) < 0) {
    if (errno != EINTR) return Status::Failure(SystemMessage("cannot wait for " + argv[0], errno));
  }
  result->exit_status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
  return Status::Ok();
}

}  // namespace perch
