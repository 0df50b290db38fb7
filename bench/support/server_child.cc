// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// ServerChild and the /proc readers (server_child.h).

#include "bench/support/server_child.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"
#include "absl/time/clock.h"

extern char** environ;

namespace headeye::bench {
namespace {

double Seconds(const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; }

ChildExit ToChildExit(int status, const rusage& usage) {
  ChildExit exit;
  exit.exited = WIFEXITED(status);
  exit.exit_code = exit.exited ? WEXITSTATUS(status) : 0;
  exit.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  exit.cpu_s = Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
  return exit;
}

std::string ReadWhole(const std::string& path) {
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
}

}  // namespace

std::string DescribeExit(const ChildExit& exit) {
  if (exit.exited) return absl::StrCat("exit ", exit.exit_code);
  return absl::StrCat("killed by SIG", sigabbrev_np(exit.signal));
}

ServerChild::~ServerChild() {
  if (running()) Stop().IgnoreError();
}

absl::Status ServerChild::Start(std::vector<std::string> argv,
                                const std::string& port_file,
                                const std::string& log_file,
                                absl::Duration timeout) {
  if (running()) return absl::FailedPreconditionError("a child runs already");
  std::remove(port_file.c_str());
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log_file.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_file.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
  }
  const int error =
      posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (error != 0) {
    pid_ = -1;
    return absl::UnavailableError(
        absl::StrCat("cannot start ", argv[0], ": ", strerror(error)));
  }
  const absl::Time deadline = absl::Now() + timeout;
  while (absl::Now() < deadline) {
    if (absl::SimpleAtoi(ReadWhole(port_file), &port_) && port_ > 0) {
      return absl::OkStatus();
    }
    int status = 0;
    rusage usage;
    if (wait4(pid_, &status, WNOHANG, &usage) == pid_) {
      pid_ = -1;
      return absl::UnavailableError(
          absl::StrCat(argv[0], " ended before it served (",
                       DescribeExit(ToChildExit(status, usage)), ")"));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  Signal(SIGKILL);
  Wait(absl::InfiniteDuration()).IgnoreError();
  return absl::UnavailableError(absl::StrCat(argv[0], " wrote no port to ",
                                             port_file, " within ",
                                             absl::FormatDuration(timeout)));
}

double ServerChild::CpuSeconds() const {
  if (!running()) return 0;
  return ProcessCpuSeconds(pid_).value_or(0.0);
}

void ServerChild::Signal(int signal) const {
  if (running()) kill(pid_, signal);
}

absl::StatusOr<ChildExit> ServerChild::Wait(absl::Duration timeout) {
  if (!running()) return absl::FailedPreconditionError("no child runs");
  const absl::Time deadline = absl::Now() + timeout;
  for (;;) {
    int status = 0;
    rusage usage;
    const pid_t waited = wait4(pid_, &status, WNOHANG, &usage);
    if (waited == pid_) {
      pid_ = -1;
      port_ = 0;
      return ToChildExit(status, usage);
    }
    if (waited < 0) {
      pid_ = -1;
      return absl::InternalError(absl::StrCat("wait4: ", strerror(errno)));
    }
    if (absl::Now() >= deadline) {
      return absl::DeadlineExceededError(absl::StrCat(
          "the child still runs after ", absl::FormatDuration(timeout)));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

absl::StatusOr<ChildExit> ServerChild::Stop(absl::Duration timeout) {
  if (!running()) return absl::FailedPreconditionError("no child runs");
  Signal(SIGTERM);
  absl::StatusOr<ChildExit> exit = Wait(timeout);
  if (exit.status().code() == absl::StatusCode::kDeadlineExceeded) {
    Signal(SIGKILL);
    return Wait(absl::InfiniteDuration());
  }
  return exit;
}

absl::StatusOr<ProcessMemory> ReadProcessMemory(pid_t pid) {
  std::istringstream in(ReadWhole(absl::StrCat("/proc/", pid, "/status")));
  ProcessMemory memory;
  int found = 0;
  for (std::string line; std::getline(in, line);) {
    // "VmRSS:\t   12345 kB"
    const std::vector<absl::string_view> words =
        absl::StrSplit(line, absl::ByAnyChar(" \t"), absl::SkipEmpty());
    if (words.size() < 2) continue;
    int64_t* field = words[0] == "VmRSS:"   ? &memory.rss_kib
                     : words[0] == "VmHWM:" ? &memory.hwm_kib
                                            : nullptr;
    if (field != nullptr && absl::SimpleAtoi(words[1], field)) ++found;
  }
  if (found != 2) {
    return absl::NotFoundError(
        absl::StrCat("no VmRSS and VmHWM in /proc/", pid, "/status"));
  }
  return memory;
}

absl::StatusOr<int> CountOpenFds(pid_t pid) {
  const std::string path = absl::StrCat("/proc/", pid, "/fd");
  DIR* dir = opendir(path.c_str());
  if (dir == nullptr) {
    return absl::NotFoundError(absl::StrCat("cannot list ", path));
  }
  int count = 0;
  while (const dirent* entry = readdir(dir)) {
    if (entry->d_name[0] != '.') ++count;
  }
  closedir(dir);
  return count;
}

absl::StatusOr<double> ProcessCpuSeconds(pid_t pid) {
  const std::string text = ReadWhole(absl::StrCat("/proc/", pid, "/stat"));
  // The command name (field 2) is in parentheses and may hold spaces: the
  // fields after the last ')' start at field 3 (state).
  const size_t close = text.rfind(')');
  if (close == std::string::npos || close + 2 >= text.size()) {
    return absl::NotFoundError(absl::StrCat("no /proc/", pid, "/stat"));
  }
  const std::vector<absl::string_view> fields =
      absl::StrSplit(absl::string_view(text).substr(close + 2), ' ');
  double utime = 0, stime = 0;  // Fields 14 and 15, clock ticks.
  if (fields.size() < 13 || !absl::SimpleAtod(fields[11], &utime) ||
      !absl::SimpleAtod(fields[12], &stime)) {
    return absl::DataLossError(absl::StrCat("unreadable /proc/", pid, "/stat"));
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

}  // namespace headeye::bench
