#include "tools/sweep/pool.h"

#include "common/time/clock.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace teleprog::sweep {
namespace {

struct Running {
  std::size_t index;
  double start_s;
  bool killed = false;
};

[[noreturn]] void child(const Job& job) {
  const int fd = ::open(job.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  int status = 0;
  try {
    const std::string text = job.work();
    std::ofstream(job.result_path, std::ios::trunc) << text;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "job failed: %s\n", e.what());
    status = 3;
  }
  std::fflush(nullptr);
  ::_exit(status);
}

JobResult collect(const Job& job, int status, const Running& r, double timeout_s) {
  JobResult out;
  out.wall_s = time::SteadyClock::steady_now_s() - r.start_s;
  if (r.killed) {
    out.failure = "timed out after " + std::to_string(static_cast<int>(timeout_s)) + " s";
  } else if (WIFSIGNALED(status)) {
    out.failure = "crashed (signal " + std::to_string(WTERMSIG(status)) + ")";
  } else if (WEXITSTATUS(status) != 0) {
    out.failure = "exit status " + std::to_string(WEXITSTATUS(status));
  } else {
    std::ifstream in(job.result_path);
    std::stringstream text;
    text << in.rdbuf();
    out.ok = static_cast<bool>(in);
    out.text = text.str();
    if (!out.ok) out.failure = "no result written";
  }
  std::remove(job.result_path.c_str());
  return out;
}

void kill_overdue(std::map<pid_t, Running>& running, double timeout_s) {
  if (timeout_s <= 0) return;
  const double now = time::SteadyClock::steady_now_s();
  for (auto& [pid, r] : running) {
    if (!r.killed && now - r.start_s > timeout_s) {
      ::kill(pid, SIGKILL);
      r.killed = true;
    }
  }
}

}  // namespace

void run_forked(const std::vector<Job>& jobs, int parallel, double timeout_s,
                const std::function<void(std::size_t, const JobResult&)>& on_done) {
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < std::max(1, parallel)) {
      std::fflush(nullptr);  // nothing buffered may be written twice
      const pid_t pid = ::fork();
      if (pid < 0) {
        if (running.empty()) throw std::runtime_error("cannot start a run (fork failed)");
        break;  // wait for one to end
      }
      if (pid == 0) child(jobs[next]);
      running[pid] = {next++, time::SteadyClock::steady_now_s()};
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, timeout_s > 0 ? WNOHANG : 0);
    if (pid <= 0) {
      kill_overdue(running, timeout_s);
      ::usleep(20000);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Running r = it->second;
    running.erase(it);
    on_done(r.index, collect(jobs[r.index], status, r, timeout_s));
  }
}

}  // namespace teleprog::sweep
