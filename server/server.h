// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye-server minus flag parsing and signals: the gRPC server with the
// HeadEyeService, the standard health service (grpc.health.v1) and server
// reflection (when switched on), its own accept loop (which outlives a
// descriptor shortage), its limits (docs/reliability.md), TLS,
// the Prometheus endpoint, and its orderly shutdown. main() fills
// ServerOptions and calls RunServer; tests and the bench start a
// HeadEyeServer in-process.

#ifndef HEADEYE_SERVER_SERVER_H_
#define HEADEYE_SERVER_SERVER_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "headeye/model/tables.h"
#include "server/metrics.h"
#include "server/model_registry.h"
#include "server/server_options.h"
#include "server/service.h"

namespace headeye::server {

// The name the service's own health status is kept under, beside the
// server-wide "" (grpc.health.v1 HealthCheckRequest.service).
inline constexpr char kServiceName[] = "headeye.v1.HeadEyeService";

// One line describing the model served, for the start-up log: the tables'
// rows and frame rate and the oculomotor range.
std::string DescribeModel(const ModelTables& tables);

class HeadEyeServer {
 public:
  // Validates `options`, listens and starts serving; health is SERVING for
  // "" and kServiceName once this returns. Errors: INVALID_ARGUMENT for bad
  // options (naming the flag), NOT_FOUND when a TLS file cannot be read,
  // UNAVAILABLE when an address cannot be bound (or the TLS files are no
  // valid certificate and key). The models are `tables` as the built-in
  // "paper" and the files of options.models (ModelRegistry::FromFlags:
  // INVALID_ARGUMENT naming --model, the file and the JSON field).
  // `tables` must outlive the call; the server keeps its own copies.
  static absl::StatusOr<std::unique_ptr<HeadEyeServer>> Start(
      const ServerOptions& options,
      const ModelTables& tables = DefaultModelTables());

  ~HeadEyeServer();  // Shuts down with no grace if Shutdown was not called.

  // The port bound (the one picked, for "host:0").
  int port() const { return port_; }
  // The metrics port bound, 0 without --metrics_listen.
  int metrics_port() const {
    return metrics_http_ != nullptr ? metrics_http_->port() : 0;
  }
  const HeadEyeServiceImpl& service() const { return *service_; }
  const ModelRegistry& models() const { return *models_; }

  // Health turns NOT_SERVING ("" and kServiceName) while calls are still
  // accepted and served: the start of the drain window.
  void BeginDrain();
  // How often accept() found no descriptor (or buffer) free; each time the
  // connection waited in the backlog and was accepted on a retry.
  uint64_t accept_shortages() const;

  // The orderly stop: health turns NOT_SERVING, new calls are refused, calls
  // in flight get `grace` to finish and are cancelled after it. Blocks until
  // every call is done. Call once, from a normal thread (not a signal
  // handler, not a gRPC callback).
  void Shutdown(absl::Duration grace);

 private:
  class AcceptLoop;
  HeadEyeServer();

  std::unique_ptr<AcceptLoop> accept_loop_;
  std::unique_ptr<const ModelRegistry> models_;
  std::unique_ptr<HeadEyeServiceImpl> service_;
  std::unique_ptr<grpc::Server> server_;
  std::unique_ptr<MetricsHttpServer> metrics_http_;
  int port_ = 0;
  bool shut_down_ = false;
};

// What headeye-server does: sets the log level, starts the server, logs one
// start-up line with the address and the model, writes options.port_file,
// blocks in `wait_for_stop` (main waits there for SIGTERM or SIGINT), then
// shuts down with options.shutdown_grace. Returns the process exit code: 0
// after an orderly stop, 2 for bad options, 1 when the server cannot start.
int RunServer(const ServerOptions& options,
              const std::function<void()>& wait_for_stop);

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_SERVER_H_
