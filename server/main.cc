// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server: serves headeye.v1.HeadEyeService (plus grpc.health.v1 and,
// with --reflection, server reflection) until SIGTERM or SIGINT, then drains
// and stops in order. The
// limits and their defaults are explained in docs/reliability.md.

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <iostream>
#include <string>
#include <utility>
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
ABSL_FLAG(int, max_calls_total, headeye::server::kDefaultMaxCallsTotal,
          "headeye.v1 calls in flight at once over all connections; one more "
          "is refused with RESOURCE_EXHAUSTED. [1, 2147483647].");
ABSL_FLAG(int, max_calls_per_client, headeye::server::kDefaultMaxCallsPerClient,
          "Of --max_calls_total, the most one client (peer address, or its "
          "mTLS identity) may hold; one more is refused with "
          "RESOURCE_EXHAUSTED and a retry hint. 0 = a quarter of "
          "--max_calls_total (at least 1). [0, 2147483647].");
ABSL_FLAG(std::string, client_metadata_key, "",
          "Behind a front that sets it (the pod's nginx): the request "
          "metadata key whose value is the client for "
          "--max_calls_per_client, e.g. x-headeye-client. Empty: the peer "
          "address. Only where nothing but the front reaches the server.");
ABSL_FLAG(absl::Duration, stream_stall_timeout,
          headeye::server::kDefaultStreamStallTimeout,
          "A stream none of whose writes completes for this long (the client "
          "stopped reading) is cancelled and its slot freed, e.g. 30s; 0 = "
          "never.");
ABSL_FLAG(int, max_receive_message_bytes,
          headeye::server::kDefaultMaxReceiveMessageBytes,
          "Largest request message accepted, bytes; a bigger one is refused "
          "with RESOURCE_EXHAUSTED. [256, 67108864].");
ABSL_FLAG(int, memory_quota_mib, headeye::server::kDefaultMemoryQuotaMib,
          "gRPC resource quota for transport buffers, MiB; it bounds what an "
          "oversized request costs. [1, 1048576].");
ABSL_FLAG(int, max_threads, headeye::server::kDefaultMaxThreads,
          "gRPC resource quota for threads. [4, 65536].");
ABSL_FLAG(int, heap_retain_mib, headeye::server::kDefaultHeapRetainMib,
          "Freed heap memory each malloc arena keeps for reuse instead of "
          "returning it to the kernel, MiB; 0 = glibc's defaults. [0, 2047].");
ABSL_FLAG(absl::Duration, max_connection_idle,
          headeye::server::kDefaultMaxConnectionIdle,
          "A connection with no call for this long is closed (GOAWAY), e.g. "
          "120s; 0 = never.");
ABSL_FLAG(absl::Duration, keepalive_time,
          headeye::server::kDefaultKeepaliveTime,
          "The server pings a connection silent for this long, e.g. 60s; "
          "[1s, 596h].");
ABSL_FLAG(absl::Duration, keepalive_timeout,
          headeye::server::kDefaultKeepaliveTimeout,
          "A connection whose ping is not acknowledged within this is "
          "closed, e.g. 20s.");
ABSL_FLAG(bool, keepalive_permit_without_calls, false,
          "Allow keepalive pings on connections with no call in flight "
          "(from clients, and sent by the server); otherwise such client "
          "pings are strikes and two of them close the connection.");
ABSL_FLAG(absl::Duration, keepalive_min_client_interval,
          headeye::server::kDefaultKeepaliveMinClientInterval,
          "Clients may ping at most this often (more often is a strike), "
          "e.g. 10s.");
ABSL_FLAG(absl::Duration, shutdown_grace,
          headeye::server::kDefaultShutdownGrace,
          "After SIGTERM/SIGINT, how long in-flight calls get to finish "
          "before they are cancelled, e.g. 10s; [0, 596h].");
ABSL_FLAG(absl::Duration, drain_window, headeye::server::kDefaultDrainWindow,
          "After SIGTERM/SIGINT, how long health says NOT_SERVING while calls "
          "are still served (so probes and balancers see it before the "
          "listener closes), e.g. 5s; ends early once no stream has been in "
          "flight for 250ms; 0 = refuse at once. [0, 596h].");
ABSL_FLAG(absl::Duration, max_connection_age,
          headeye::server::kDefaultMaxConnectionAge,
          "Connections are closed gracefully after this long so clients "
          "re-resolve and spread over replicas, e.g. 300s; 0 = unlimited.");
ABSL_FLAG(absl::Duration, max_connection_age_grace,
          headeye::server::kDefaultMaxConnectionAgeGrace,
          "Calls in flight on a connection past --max_connection_age get this "
          "long to finish before they are cancelled, e.g. 120s.");
ABSL_FLAG(uint32_t, max_frames_per_call,
          headeye::server::kDefaultMaxFramesPerCall,
          "Most frames one gaze-script call may produce, [1, 3600001].");
ABSL_FLAG(std::string, tls_cert, "",
          "PEM certificate chain of the server; with --tls_key, serve TLS "
          "instead of plaintext.");
ABSL_FLAG(std::string, tls_key, "", "PEM private key for --tls_cert.");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA bundle; if set, every client must present a certificate "
          "signed by it (mutual TLS).");
ABSL_FLAG(absl::Duration, tls_reload_interval,
          headeye::server::kDefaultTlsReloadInterval,
          "How often --tls_cert, --tls_key and --tls_client_ca are read "
          "again; new connections get the new files (rotation without a "
          "restart). [1s, 24h].");
ABSL_FLAG(bool, reflection, false,
          "Serve grpc.reflection.v1alpha (for grpcurl, buf curl); off by "
          "default, --reflection switches it on.");
ABSL_FLAG(std::string, metrics_listen, "",
          "host:port of a plain-HTTP Prometheus endpoint (GET /metrics), "
          "e.g. 0.0.0.0:9090; empty = none.");
ABSL_FLAG(std::string, log_format, headeye::server::kDefaultLogFormat,
          "text (timestamp, level letter, sentence) or json (one object per "
          "line).");
ABSL_FLAG(int, invalid_call_logs_per_second,
          headeye::server::kDefaultInvalidCallLogsPerSecond,
          "At most this many warn lines per second about refused or failed "
          "calls; the next line says how many were dropped. 0 = none.");
ABSL_FLAG(std::string, log_level, headeye::server::kDefaultLogLevel,
          "trace, debug (one line per call), info (start-up and shutdown), "
          "warn (one line per failed call) or error.");
// --model is repeatable, which absl flags are not (a second value replaces
// the first, and a vector flag splits at commas, which paths may hold):
// main() takes every --model out of argv itself (TakeModelFlags); the flag
// is defined so that --help and --helpfull document it.
ABSL_FLAG(std::string, model, "",
          "NAME=FILE: also serve the model file FILE (headeye calibrate "
          "writes one; docs/calibration.md) under NAME, which requests "
          "select with GazeRequest.model. Repeatable; NAME must be unique "
          "and not 'paper' (the built-in model, always served). A bad value "
          "or file stops the server at start-up (exit code 2).");
ABSL_FLAG(std::string, port_file, "",
          "If set, the bound port is written to this file once serving "
          "(useful with port 0).");

namespace {

constexpr char kUsage[] =
    "headeye-server [--listen HOST:PORT] [--max-concurrent-streams N]\n"
    "               [--shutdown-grace 10s] [--max-connection-age 300s]\n"
    "               [--tls-cert FILE --tls-key FILE [--tls-client-ca FILE]]\n"
    "               [--metrics-listen HOST:PORT] [--log-format text|json]\n"
    "               [--log-level info] [--port-file FILE]\n"
    "               [--model NAME=FILE]... [limits...]\n"
    "\n"
    "Serves headeye.v1.HeadEyeService, grpc.health.v1.Health and (with\n"
    "--reflection) server reflection v1alpha over HTTP/2, plaintext or TLS.\n"
    "SIGTERM or SIGINT: health turns NOT_SERVING, calls are still served\n"
    "for the drain window, then new calls are refused and in-flight calls\n"
    "get the shutdown grace, exit 0. A second signal exits at once\n"
    "(status 1).";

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

// Moves the value of every --model NAME=FILE (or --model=NAME=FILE, one
// dash or two) from `args` to `models`, in order; false when the last
// argument is a --model without a value.
bool TakeModelFlags(std::vector<std::string>* args,
                    std::vector<std::string>* models) {
  std::vector<std::string> kept;
  for (size_t i = 0; i < args->size(); ++i) {
    const std::string& arg = (*args)[i];
    if (i > 0 && arg == "--") {
      kept.insert(kept.end(), args->begin() + i, args->end());
      break;
    }
    if (i > 0 && (arg == "--model" || arg == "-model")) {
      if (i + 1 == args->size()) return false;
      models->push_back((*args)[++i]);
      continue;
    }
    if (i > 0 &&
        (arg.rfind("--model=", 0) == 0 || arg.rfind("-model=", 0) == 0)) {
      models->push_back(arg.substr(arg.find('=') + 1));
      continue;
    }
    kept.push_back(arg);
  }
  *args = std::move(kept);
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(kUsage);
  if (headeye::WantsHelp(argc, argv)) {
    headeye::PrintHelp(kUsage, "server/main.cc", std::cout);
    return 0;
  }
  std::vector<std::string> args = headeye::NormalizeFlagNames(argc, argv);
  std::vector<std::string> models;
  if (!TakeModelFlags(&args, &models)) {
    fprintf(stderr,
            "headeye-server: --model: missing its value NAME=FILE; see "
            "headeye-server --help\n");
    return 2;
  }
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
  options.max_calls_total = absl::GetFlag(FLAGS_max_calls_total);
  options.max_calls_per_client = absl::GetFlag(FLAGS_max_calls_per_client);
  options.client_metadata_key = absl::GetFlag(FLAGS_client_metadata_key);
  options.stream_stall_timeout = absl::GetFlag(FLAGS_stream_stall_timeout);
  options.max_receive_message_bytes =
      absl::GetFlag(FLAGS_max_receive_message_bytes);
  options.memory_quota_mib = absl::GetFlag(FLAGS_memory_quota_mib);
  options.max_threads = absl::GetFlag(FLAGS_max_threads);
  options.heap_retain_mib = absl::GetFlag(FLAGS_heap_retain_mib);
  options.max_connection_idle = absl::GetFlag(FLAGS_max_connection_idle);
  options.keepalive_time = absl::GetFlag(FLAGS_keepalive_time);
  options.keepalive_timeout = absl::GetFlag(FLAGS_keepalive_timeout);
  options.keepalive_permit_without_calls =
      absl::GetFlag(FLAGS_keepalive_permit_without_calls);
  options.keepalive_min_client_interval =
      absl::GetFlag(FLAGS_keepalive_min_client_interval);
  options.shutdown_grace = absl::GetFlag(FLAGS_shutdown_grace);
  options.drain_window = absl::GetFlag(FLAGS_drain_window);
  options.max_connection_age = absl::GetFlag(FLAGS_max_connection_age);
  options.max_connection_age_grace =
      absl::GetFlag(FLAGS_max_connection_age_grace);
  options.max_frames_per_call = absl::GetFlag(FLAGS_max_frames_per_call);
  options.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  options.tls_key = absl::GetFlag(FLAGS_tls_key);
  options.tls_client_ca = absl::GetFlag(FLAGS_tls_client_ca);
  options.tls_reload_interval = absl::GetFlag(FLAGS_tls_reload_interval);
  options.reflection = absl::GetFlag(FLAGS_reflection);
  options.metrics_listen = absl::GetFlag(FLAGS_metrics_listen);
  options.log_format = absl::GetFlag(FLAGS_log_format);
  options.invalid_call_logs_per_second =
      absl::GetFlag(FLAGS_invalid_call_logs_per_second);
  options.log_level = absl::GetFlag(FLAGS_log_level);
  options.port_file = absl::GetFlag(FLAGS_port_file);
  options.models = std::move(models);
  return headeye::server::RunServer(options, WaitForStopSignal);
}
