// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A server as a child process of a bench tool, and what /proc says about a
// process: the tools run the server they measure as a child so that its CPU
// time, memory and file descriptors are its own alone, learn the port it
// bound from its --port-file, and stop it, kill it or wait for it as the
// measurement needs. Linux only (/proc, posix_spawn).

#ifndef HEADEYE_BENCH_SUPPORT_SERVER_CHILD_H_
#define HEADEYE_BENCH_SUPPORT_SERVER_CHILD_H_

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"

namespace headeye::bench {

// How a waited-for child ended, and the CPU time it used in all.
struct ChildExit {
  bool exited = false;  // By exit(); then exit_code is set.
  int exit_code = 0;
  int signal = 0;      // The signal that killed it when !exited.
  double cpu_s = 0.0;  // User + system CPU over its whole life, seconds.
};

// "exit 0", "exit 1", "killed by SIGKILL".
std::string DescribeExit(const ChildExit& exit);

// A server child process and the port it bound. Not copyable; the
// destructor stops a child still running (Stop).
class ServerChild {
 public:
  ServerChild() = default;
  ~ServerChild();
  ServerChild(const ServerChild&) = delete;
  ServerChild& operator=(const ServerChild&) = delete;

  // Spawns argv[0] with argv (which must make the child write the port it
  // serves on, decimal, to `port_file`, removed here first) and waits for
  // that file, at most `timeout`. stderr goes to `log_file` (appended;
  // "" leaves it to this process's). UNAVAILABLE when the child cannot be
  // spawned, exits before it writes the port, or times out (it is killed).
  absl::Status Start(std::vector<std::string> argv,
                     const std::string& port_file,
                     const std::string& log_file = "",
                     absl::Duration timeout = absl::Seconds(10));

  bool running() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }
  int port() const { return port_; }

  // User + system CPU time so far, seconds, from /proc (0 when gone).
  double CpuSeconds() const;

  // Sends `signal` to the child (no-op when none runs).
  void Signal(int signal) const;

  // Waits at most `timeout` for the child to end. DEADLINE_EXCEEDED when it
  // still runs then (it keeps running), FAILED_PRECONDITION when none runs.
  absl::StatusOr<ChildExit> Wait(absl::Duration timeout);

  // SIGTERM, then waits for the exit (SIGKILL after `timeout`).
  absl::StatusOr<ChildExit> Stop(absl::Duration timeout = absl::Seconds(30));

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

// Resident set size now and its peak (VmRSS, VmHWM of /proc/PID/status),
// KiB.
struct ProcessMemory {
  int64_t rss_kib = 0;
  int64_t hwm_kib = 0;
};
absl::StatusOr<ProcessMemory> ReadProcessMemory(pid_t pid);

// Open file descriptors of `pid` (entries of /proc/PID/fd).
absl::StatusOr<int> CountOpenFds(pid_t pid);

// User + system CPU time of `pid` so far, seconds (/proc/PID/stat).
absl::StatusOr<double> ProcessCpuSeconds(pid_t pid);

}  // namespace headeye::bench

#endif  // HEADEYE_BENCH_SUPPORT_SERVER_CHILD_H_
