#include "walk/server/server_process.hpp"

#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace walk::server {

ServerProcess::ServerProcess(const std::string& executable, const std::vector<std::string>& args,
                             const std::string& output_path) {
  if (access(executable.c_str(), X_OK) != 0) throw std::runtime_error("walk-server executable '" + executable + "' not found");
  std::vector<std::string> argv_s{executable};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed for walk-server");
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);
    if (!output_path.empty()) {
      const int fd = open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd >= 0) {
        dup2(fd, 1);
        dup2(fd, 2);
        close(fd);
      }
    }
    // walk-server honours CYCLONEDDS_URI; a child started here talks to its parent, whose domain is
    // the embedded loopback one unless --dds-config names another (passed on in `args`).
    unsetenv("CYCLONEDDS_URI");
    execv(executable.c_str(), argv.data());
    _exit(127);
  }
}

ServerProcess::~ServerProcess() { stop(); }

void ServerProcess::kill(int signal) {
  if (pid_ > 0 && !reaped_) ::kill(pid_, signal);
}

bool ServerProcess::alive() {
  if (reaped_ || pid_ <= 0) return false;
  int st = 0;
  if (waitpid(pid_, &st, WNOHANG) == pid_) {
    reaped_ = true;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return false;
  }
  return true;
}

int ServerProcess::stop() {
  if (pid_ <= 0 || reaped_) return status_;
  ::kill(pid_, SIGTERM);
  for (int i = 0; i < 500; ++i) {
    if (!alive()) return status_;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid_, SIGKILL);
  int st = 0;
  waitpid(pid_, &st, 0);
  reaped_ = true;
  status_ = 128 + SIGKILL;
  return status_;
}

std::string defaultServerExecutable(const char* argv0) {
  // An installed tool (<prefix>/bin) runs the walk-server installed with it.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path next_to_exe = exe.parent_path() / "walk-server";
    if (access(next_to_exe.c_str(), X_OK) == 0) return next_to_exe.string();
  }
#ifdef WALK_SERVER_EXECUTABLE
  if (access(WALK_SERVER_EXECUTABLE, X_OK) == 0) return WALK_SERVER_EXECUTABLE;
#endif
  return (std::filesystem::path(argv0).parent_path() / "walk-server").string();
}

}  // namespace walk::server
