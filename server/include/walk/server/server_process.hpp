#pragma once
// A walk-server child process for the tools that start their own server (walk-scenarios,
// walk-demo): fork + exec with the given arguments; the child gets SIGTERM when the parent dies
// (PR_SET_PDEATHSIG), and stop() (also the destructor) sends SIGTERM, waits up to 5 s, then
// SIGKILLs it: no server is left behind.
#include <string>
#include <sys/types.h>
#include <vector>

namespace walk::server {

class ServerProcess {
 public:
  // Throws std::runtime_error when the executable does not exist or fork fails.
  // output_path: the child's stdout and stderr go to this file (empty: inherited).
  ServerProcess(const std::string& executable, const std::vector<std::string>& args,
                const std::string& output_path = "");
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;
  bool alive();
  int stop();  // exit status (or 128 + signal); idempotent
  void kill(int signal);  // sends the signal (SIGKILL: a crashed process); alive() / stop() reap it
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

// The walk-server next to the running executable (installed tools), else the one built with this
// tree (WALK_SERVER_EXECUTABLE), else "walk-server" next to argv0.
std::string defaultServerExecutable(const char* argv0);

}  // namespace walk::server
