// LocalRunner.cpp — see LocalRunner.hpp.
#include "sim_host/campaign/LocalRunner.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <map>

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, for posix_spawn

namespace auv::sim::campaign {

namespace {

/// Starts one draw; returns its pid, or −1.
pid_t startDraw(const LocalPlan& plan, std::uint64_t k) {
  std::vector<std::string> args;
  args.push_back(plan.program);
  args.emplace_back("run");
  args.insert(args.end(), plan.run_args.begin(), plan.run_args.end());
  args.emplace_back("--draw");
  args.push_back(std::to_string(k));
  std::vector<char*> argv;
  argv.reserve(args.size() + 1U);
  for (std::string& a : args) {
    argv.push_back(a.data());
  }
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, plan.program.c_str(), nullptr, nullptr, argv.data(), environ) != 0) {
    return -1;
  }
  return pid;
}

}  // namespace

std::string selfExecutable() {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string{} : p.string();
}

LocalOutcome runLocal(const LocalPlan& plan, std::ostream& log) {
  LocalOutcome out;
  const int jobs = plan.jobs < 1 ? 1 : plan.jobs;
  std::map<pid_t, std::uint64_t> running;
  std::uint64_t next = 0U;
  std::uint64_t done = 0U;
  while (next < plan.draws || !running.empty()) {
    while (next < plan.draws && static_cast<int>(running.size()) < jobs) {
      const pid_t pid = startDraw(plan, next);
      if (pid < 0) {
        log << "draw " << next << ": cannot start " << plan.program << "\n";
        ++out.failed;
        out.failed_draws.push_back(next);
      } else {
        running.emplace(pid, next);
        ++out.started;
      }
      ++next;
    }
    if (running.empty()) {
      continue;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        continue;
      }
      break;  // no child left to wait for (should not happen: `running` is not empty)
    }
    const auto it = running.find(pid);
    if (it == running.end()) {
      continue;
    }
    const std::uint64_t k = it->second;
    running.erase(it);
    ++done;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      ++out.failed;
      out.failed_draws.push_back(k);
      log << "draw " << k << ": failed (" << (WIFEXITED(status) ? "exit " : "signal ")
          << (WIFEXITED(status) ? WEXITSTATUS(status) : WTERMSIG(status)) << ")\n";
    }
  }
  log << "local: " << done << " of " << plan.draws << " draws finished, " << out.failed << " failed\n";
  return out;
}

}  // namespace auv::sim::campaign
