// Copyright 2026 The headeye Authors.
//
// headeye-server: serves headeye.v1.HeadEyeService (plus grpc.health.v1 and
// server reflection) until SIGTERM or SIGINT, then stops in order.

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/time/time.h"
#include "common/flag_help.h"
#include "common/flag_names.h"
#include "server/server.h"
#include "server/server_options.h"

ABSL_FLAG(std::string, listen, headeye::server::kDefaultListen,
          "Address to listen on, host:port: 127.0.0.1:50051 (default, "
          "loopback only), 0.0.0.0:50051 (all interfaces, e.g. in a "
          "container), [::1]:50051; port 0 picks a free port.");
ABSL_FLAG(int, max_concurrent_streams,
          headeye::server::kDefaultMaxConcurrentStreams,
          "Concurrent calls per HTTP/2 connection, [1, 2147483647].");
ABSL_FLAG(absl::Duration, shutdown_grace,
          headeye::server::kDefaultShutdownGrace,
          "After SIGTERM/SIGINT, how long in-flight calls get to finish "
          "before they are cancelled, e.g. 10s; [0, 596h].");
ABSL_FLAG(absl::Duration, max_connection_age,
          headeye::server::kDefaultMaxConnectionAge,
          "Connections are closed gracefully after this long so clients "
          "re-resolve and spread over replicas, e.g. 300s; 0 = unlimited.");
ABSL_FLAG(std::string, log_level, headeye::server::kDefaultLogLevel,
          "trace, debug (one line per call), info (start-up and shutdown), "
          "warn (one line per failed call) or error.");
ABSL_FLAG(std::string, port_file, "",
          "If set, the bound port is written to this file once serving "
          "(useful with port 0).");

namespace {

constexpr char kUsage[] =
    "headeye-server [--listen HOST:PORT] [--max-concurrent-streams N]\n"
    "               [--shutdown-grace 10s] [--max-connection-age 300s]\n"
    "               [--log-level info] [--port-file FILE]\n"
    "\n"
    "Serves headeye.v1.HeadEyeService, grpc.health.v1.Health and server\n"
    "reflection (v1alpha) over insecure HTTP/2. SIGTERM or SIGINT: health\n"
    "turns NOT_SERVING, new calls are refused, in-flight calls get the\n"
    "shutdown grace, exit 0. A second signal exits at once (status 1).";

// The signal handler only records the signal and wakes the main thread
// through a pipe (both async-signal-safe); the shutdown itself runs on the
// main thread.
std::atomic<int> signals_received{0};
int wake_pipe[2] = {-1, -1};

void OnStopSignal(int /*signal*/) {
  if (signals_received.fetch_add(1) > 0) _exit(1);
  const char byte = 1;
  [[maybe_unused]] ssize_t n = write(wake_pipe[1], &byte, 1);
}

sigset_t StopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  return signals;
}

// Installs the handler and blocks both signals in this thread, before any
// other thread exists, so that every thread gRPC starts inherits the block
// and the signals reach only the main thread once WaitForStopSignal
// unblocks them (a signal that arrives earlier waits, pending). Without
// that a gRPC thread parked in a futex could take the signal, and under
// ThreadSanitizer, which runs handlers at the thread's next intercepted
// call, the handler would not run at all.
bool InstallStopHandlers() {
  if (pipe2(wake_pipe, O_CLOEXEC) != 0) return false;
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  // No SA_RESTART: the main thread's read() must return (EINTR) for the
  // handler to run under ThreadSanitizer, which defers handlers to the end
  // of the interrupted call; a restarted read would never end.
  action.sa_flags = 0;
  const sigset_t signals = StopSignals();
  return sigaction(SIGTERM, &action, nullptr) == 0 &&
         sigaction(SIGINT, &action, nullptr) == 0 &&
         pthread_sigmask(SIG_BLOCK, &signals, nullptr) == 0;
}

void WaitForStopSignal() {
  const sigset_t signals = StopSignals();
  pthread_sigmask(SIG_UNBLOCK, &signals, nullptr);
  char byte;
  while (read(wake_pipe[0], &byte, 1) < 0 && errno == EINTR) {
  }
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(kUsage);
  if (headeye::WantsHelp(argc, argv)) {
    headeye::PrintHelp(kUsage, "server/main.cc", std::cout);
    return 0;
  }
  std::vector<std::string> args = headeye::NormalizeFlagNames(argc, argv);
  std::vector<char*> arg_pointers;
  for (std::string& arg : args) arg_pointers.push_back(arg.data());
  std::vector<char*> positional = absl::ParseCommandLine(
      static_cast<int>(arg_pointers.size()), arg_pointers.data());
  if (positional.size() != 1) {
    fprintf(stderr,
            "headeye-server: unexpected argument '%s'; see headeye-server "
            "--help\n",
            positional[1]);
    return 2;
  }
  if (!InstallStopHandlers()) {
    perror("headeye-server: cannot install the SIGTERM/SIGINT handlers");
    return 1;
  }
  headeye::server::ServerOptions options;
  options.listen = absl::GetFlag(FLAGS_listen);
  options.max_concurrent_streams = absl::GetFlag(FLAGS_max_concurrent_streams);
  options.shutdown_grace = absl::GetFlag(FLAGS_shutdown_grace);
  options.max_connection_age = absl::GetFlag(FLAGS_max_connection_age);
  options.log_level = absl::GetFlag(FLAGS_log_level);
  options.port_file = absl::GetFlag(FLAGS_port_file);
  return headeye::server::RunServer(options, WaitForStopSignal);
}
