// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_fault: the command line of the load-and-fault tool (fault.h).
// Exit status 0 when every frame matched the model, none was lost or
// duplicated, every status was one the faults explain and the server's RSS
// and fds stayed within the thresholds; 1 otherwise; 2 for bad flags or a
// server that did not start.

#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_split.h"
#include "absl/time/time.h"
#include "bench/fault/fault.h"
#include "common/flag_names.h"

ABSL_FLAG(std::string, server_binary, HEADEYE_SERVER_PATH,
          "The headeye-server binary to start (on 127.0.0.1, port 0).");
ABSL_FLAG(std::vector<std::string>, server_args, {},
          "Extra flags for the server, comma-separated, e.g. "
          "--server_args=--max_connection_age=20s.");
ABSL_FLAG(std::string, target, "",
          "host:port of a running server to load instead (no faults).");
ABSL_FLAG(int, target_pid, 0,
          "With --target: the server's pid, for its RSS, fds and CPU.");
ABSL_FLAG(std::string, work_dir, "/tmp",
          "Where the server's port file and log (stderr) go.");
ABSL_FLAG(int, streams, 8, "Concurrent streams, >= 1.");
ABSL_FLAG(int, channels, 4,
          "Connections for the fast streams, >= 1 (slow ones get their own).");
ABSL_FLAG(absl::Duration, duration, absl::Seconds(10),
          "How long new calls are started, e.g. 60s or 5m.");
ABSL_FLAG(absl::Duration, warmup, absl::Seconds(2),
          "When each server's 'after warm-up' RSS and fd sample is taken.");
ABSL_FLAG(double, script_fraction, 0.5,
          "Share of SynthesizeScript calls among the calls, [0, 1].");
ABSL_FLAG(double, slow_fraction, 0.25,
          "Share of slow-reading streams, [0, 1].");
ABSL_FLAG(double, slow_fps, 2000,
          "A slow stream reads at most this many frames per second.");
ABSL_FLAG(double, slow_clip_s, 4,
          "A slow stream's clips have at most slow_fps * this frames.");
ABSL_FLAG(uint32_t, slow_min_frames, 2000,
          "A slow stream's clips have at least this many frames, [0, 4000]: "
          "more than gRPC's initial 64 KiB window holds.");
ABSL_FLAG(std::string, fault, "none", "none, sigterm or sigkill.");
ABSL_FLAG(int, faults, 1,
          "How many faults, evenly spaced over --duration, >= 1.");
ABSL_FLAG(bool, restart, true,
          "Restart the server on the same port after each fault (the cut "
          "streams resume); false ends the run with the first fault.");
ABSL_FLAG(absl::Duration, shutdown_grace, absl::Seconds(2),
          "The server's --shutdown_grace.");
ABSL_FLAG(uint64_t, seed, 1, "Seed of the random requests and scripts.");
ABSL_FLAG(double, max_rss_growth_mib, 32,
          "Fail when a server's RSS at its end exceeds that after warm-up by "
          "more than this, MiB.");
ABSL_FLAG(int, max_fd_growth, 8,
          "Fail when a server's open fds at its end exceed those after "
          "warm-up by more than this.");
ABSL_FLAG(bool, progress, true, "A line on stderr per fault and every 10 s.");

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "headeye_fault [--streams 8] [--duration 10s] [--slow_fraction 0.25] "
      "[--fault none|sigterm|sigkill --faults K] [--target HOST:PORT]\n"
      "Loads headeye-server with random Synthesize and SynthesizeScript "
      "streams, checks every frame against the model, injects faults and "
      "samples the server's RSS and fds.");
  std::vector<std::string> args = headeye::NormalizeFlagNames(argc, argv);
  std::vector<char*> arg_pointers;
  for (std::string& arg : args) arg_pointers.push_back(arg.data());
  absl::ParseCommandLine(static_cast<int>(arg_pointers.size()),
                         arg_pointers.data());

  headeye::bench::FaultOptions options;
  options.server_binary = absl::GetFlag(FLAGS_server_binary);
  options.server_args = absl::GetFlag(FLAGS_server_args);
  options.target = absl::GetFlag(FLAGS_target);
  options.target_pid = absl::GetFlag(FLAGS_target_pid);
  options.work_dir = absl::GetFlag(FLAGS_work_dir);
  options.streams = absl::GetFlag(FLAGS_streams);
  options.channels = absl::GetFlag(FLAGS_channels);
  options.duration = absl::GetFlag(FLAGS_duration);
  options.warmup = absl::GetFlag(FLAGS_warmup);
  options.script_fraction = absl::GetFlag(FLAGS_script_fraction);
  options.slow_fraction = absl::GetFlag(FLAGS_slow_fraction);
  options.slow_fps = absl::GetFlag(FLAGS_slow_fps);
  options.slow_clip_s = absl::GetFlag(FLAGS_slow_clip_s);
  options.slow_min_frames = absl::GetFlag(FLAGS_slow_min_frames);
  absl::StatusOr<headeye::bench::Fault> fault =
      headeye::bench::ParseFault(absl::GetFlag(FLAGS_fault));
  if (!fault.ok()) {
    std::cerr << "headeye_fault: --" << fault.status().message() << "\n";
    return 2;
  }
  options.fault = *fault;
  options.fault_count = absl::GetFlag(FLAGS_faults);
  options.restart = absl::GetFlag(FLAGS_restart);
  options.shutdown_grace = absl::GetFlag(FLAGS_shutdown_grace);
  options.seed = absl::GetFlag(FLAGS_seed);
  options.max_rss_growth_mib = absl::GetFlag(FLAGS_max_rss_growth_mib);
  options.max_fd_growth = absl::GetFlag(FLAGS_max_fd_growth);
  if (absl::GetFlag(FLAGS_progress)) options.progress = &std::cerr;

  if (absl::Status s = headeye::bench::ValidateFaultOptions(options); !s.ok()) {
    std::cerr << "headeye_fault: --" << s.message() << "\n";
    return 2;
  }
  absl::StatusOr<headeye::bench::FaultReport> report =
      headeye::bench::RunFault(options);
  if (!report.ok()) {
    std::cerr << "headeye_fault: " << report.status().message() << "\n";
    return 2;
  }
  std::cout << headeye::bench::FormatReport(options, *report);
  return report->ok() ? 0 : 1;
}
