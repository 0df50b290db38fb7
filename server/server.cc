// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/server.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/memory/memory.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/time/clock.h"
#include "common/atomic_file.h"
#include "common/heap.h"
#include "grpc/health/v1/health.pb.h"
#include "grpcpp/ext/proto_server_reflection_plugin.h"
#include "grpcpp/health_check_service_interface.h"
#include "grpcpp/impl/server_builder_option.h"
#include "grpcpp/resource_quota.h"
#include "grpcpp/security/server_credentials.h"
#include "headeye/model/numbers.h"
#include "server/log.h"
#include "spdlog/spdlog.h"

namespace headeye::server {
namespace {

// Milliseconds for a gRPC channel argument; ValidateServerOptions keeps the
// durations within int32.
int ToChannelArgMs(absl::Duration d) {
  return static_cast<int>(absl::ToInt64Milliseconds(d));
}

std::string DurationOrNever(absl::Duration d, const char* never) {
  return d == absl::ZeroDuration() ? std::string(never)
                                   : absl::FormatDuration(d);
}

// `listen` with its port replaced by the one bound ("127.0.0.1:0" ->
// "127.0.0.1:41234").
std::string BoundAddress(const std::string& listen, int port) {
  const size_t colon = listen.rfind(':');
  return absl::StrCat(listen.substr(0, colon), ":", port);
}

absl::Status WritePortFile(const std::string& path, int port) {
  absl::Status written = WriteFileAtomically(path, absl::StrCat(port, "\n"));
  if (written.ok()) return written;
  return absl::Status(written.code(),
                      absl::StrCat("--port_file: ", written.message()));
}

// The whole of a PEM file; NOT_FOUND naming `flag` when it cannot be read,
// INVALID_ARGUMENT when it holds no PEM block.
absl::StatusOr<std::string> ReadPem(const char* flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return absl::NotFoundError(absl::StrCat(flag, ": cannot read ", path));
  }
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN ") == std::string::npos) {
    return absl::InvalidArgumentError(
        absl::StrCat(flag, ": ", path, " is not a PEM file"));
  }
  return text.str();
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeCredentials(
    const ServerOptions& options) {
  if (options.tls_cert.empty()) return grpc::InsecureServerCredentials();
  absl::StatusOr<std::string> cert = ReadPem("--tls_cert", options.tls_cert);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadPem("--tls_key", options.tls_key);
  if (!key.ok()) return key.status();
  grpc::SslServerCredentialsOptions ssl;
  ssl.pem_key_cert_pairs.push_back({*key, *cert});
  if (!options.tls_client_ca.empty()) {
    absl::StatusOr<std::string> ca =
        ReadPem("--tls_client_ca", options.tls_client_ca);
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
    ssl.client_certificate_request =
        GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY;
  } else {
    ssl.client_certificate_request = GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
  }
  return grpc::SslServerCredentials(ssl);
}

// Removes the reflection plugin from one builder. The plugin is registered
// process-wide (InitProtoReflectionServerBuilderPlugin), so switching it off
// for one server means taking it out of that builder's list.
class WithoutReflection final : public grpc::ServerBuilderOption {
 public:
  void UpdateArguments(grpc::ChannelArguments* /*args*/) override {}
  void UpdatePlugins(std::vector<std::unique_ptr<grpc::ServerBuilderPlugin>>*
                         plugins) override {
    for (auto it = plugins->begin(); it != plugins->end();) {
      if (dynamic_cast<grpc::reflection::ProtoServerReflectionPlugin*>(
              it->get()) != nullptr) {
        it = plugins->erase(it);
      } else {
        ++it;
      }
    }
  }
};

ServiceOptions ServiceOptionsFrom(const ServerOptions& options) {
  ServiceOptions service;
  service.max_calls_total = options.max_calls_total;
  service.max_calls_per_client = options.max_calls_per_client;
  service.stream_stall_timeout = options.stream_stall_timeout;
  service.max_frames_per_call = options.max_frames_per_call;
  service.invalid_call_logs_per_second = options.invalid_call_logs_per_second;
  service.shutdown_grace = options.shutdown_grace;
  service.max_connection_age = options.max_connection_age;
  service.max_connection_age_grace = options.max_connection_age_grace;
  return service;
}

// "paper (gaze-shift tables ...), studio (FILE, sha256 ...: ...)": every
// model served, for the start-up line.
std::string DescribeModels(const ModelRegistry& models) {
  std::vector<std::string> parts;
  for (const auto& model : models.models()) {
    parts.push_back(absl::StrCat(
        model->name, " (",
        model->path.empty()
            ? "built-in"
            : absl::StrCat(model->path, ", sha256 ", model->content_sha256),
        ": ", DescribeModel(model->tables), ")"));
  }
  return absl::StrJoin(parts, ", ");
}

}  // namespace

std::string DescribeModel(const ModelTables& tables) {
  return absl::StrCat(
      "gaze-shift tables with ", tables.rows.size(), " display-time rows [",
      FormatShortest(tables.rows.front().display_time_s), ", ",
      FormatShortest(tables.rows.back().display_time_s), "] s, durations at ",
      FormatShortest(tables.table_fps), " fps, oculomotor range ",
      FormatShortest(tables.oculomotor_range_deg),
      " deg; modes GAZE_LOCKED (default), PAPER and NATURAL");
}

absl::StatusOr<std::unique_ptr<HeadEyeServer>> HeadEyeServer::Start(
    const ServerOptions& options, const ModelTables& tables) {
  if (absl::Status s = ValidateServerOptions(options); !s.ok()) return s;
  if (absl::Status s = ValidateModelTables(tables); !s.ok()) return s;
  absl::StatusOr<std::unique_ptr<ModelRegistry>> models =
      ModelRegistry::FromFlags(options.models, tables);
  if (!models.ok()) return models.status();
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials =
      MakeCredentials(options);
  if (!credentials.ok()) return credentials.status();

  // Both are process-wide switches read when a server is built.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  // gRPC's health service has no protobuf descriptor of its own; touching
  // ours links grpc/health/v1/health.proto in, so reflection can describe
  // grpc.health.v1.Health to generic tools (buf curl --list-methods).
  grpc::health::v1::HealthCheckResponse::descriptor();

  auto server = absl::WrapUnique(new HeadEyeServer);
  server->models_ = *std::move(models);
  server->service_ = std::make_unique<HeadEyeServiceImpl>(
      server->models_.get(), ServiceOptionsFrom(options));
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.listen, *credentials, &server->port_);
  builder.RegisterService(server->service_.get());
  if (!options.reflection) {
    builder.SetOption(std::make_unique<WithoutReflection>());
  }
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS,
                             options.max_concurrent_streams);
  // Requests are tens of bytes; a bigger message is refused by gRPC with
  // RESOURCE_EXHAUSTED before it reaches the service.
  builder.SetMaxReceiveMessageSize(options.max_receive_message_bytes);
  grpc::ResourceQuota quota("headeye-server");
  quota.Resize(static_cast<size_t>(options.memory_quota_mib) << 20);
  quota.SetMaxThreads(options.max_threads);
  builder.SetResourceQuota(quota);
  // Without this a second server on the same port would bind too (gRPC sets
  // SO_REUSEPORT by default) and share its traffic silently.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  if (options.max_connection_age > absl::ZeroDuration()) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_AGE_MS,
                               ToChannelArgMs(options.max_connection_age));
    builder.AddChannelArgument(
        GRPC_ARG_MAX_CONNECTION_AGE_GRACE_MS,
        ToChannelArgMs(options.max_connection_age_grace));
  }
  if (options.max_connection_idle > absl::ZeroDuration()) {
    builder.AddChannelArgument(GRPC_ARG_MAX_CONNECTION_IDLE_MS,
                               ToChannelArgMs(options.max_connection_idle));
  }
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS,
                             ToChannelArgMs(options.keepalive_time));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS,
                             ToChannelArgMs(options.keepalive_timeout));
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS,
                             options.keepalive_permit_without_calls ? 1 : 0);
  builder.AddChannelArgument(
      GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS,
      ToChannelArgMs(options.keepalive_min_client_interval));
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MAX_PING_STRIKES, 2);
  server->server_ = builder.BuildAndStart();
  if (server->server_ == nullptr || server->port_ == 0) {
    return absl::UnavailableError(absl::StrCat(
        "--listen: cannot listen on ", options.listen,
        options.tls_cert.empty()
            ? " (address in use, or not an address of this machine)"
            : " (address in use, not an address of this machine, or "
              "--tls_cert/--tls_key are no matching certificate and key)"));
  }
  if (!options.metrics_listen.empty()) {
    absl::StatusOr<std::unique_ptr<MetricsHttpServer>> metrics =
        MetricsHttpServer::Start(options.metrics_listen,
                                 &server->service_->metrics());
    if (!metrics.ok()) return metrics.status();
    server->metrics_http_ = *std::move(metrics);
  }
  grpc::HealthCheckServiceInterface* health =
      server->server_->GetHealthCheckService();
  if (health == nullptr) {
    return absl::InternalError("gRPC's default health service is missing");
  }
  // "" (the whole server) starts SERVING; the service's own entry too.
  health->SetServingStatus(kServiceName, true);
  return server;
}

HeadEyeServer::~HeadEyeServer() {
  if (server_ != nullptr && !shut_down_) Shutdown(absl::ZeroDuration());
}

void HeadEyeServer::Shutdown(absl::Duration grace) {
  if (shut_down_) return;
  shut_down_ = true;
  service_->BeginShutdown();
  // First tell load balancers and probes (and Watch callers), then stop
  // accepting calls; in-flight calls keep running until the deadline.
  if (grpc::HealthCheckServiceInterface* health =
          server_->GetHealthCheckService()) {
    health->SetServingStatus(false);
  }
  server_->Shutdown(
      std::chrono::system_clock::now() +
      std::chrono::milliseconds(absl::ToInt64Milliseconds(grace)));
  server_->Wait();
  // Scrapes keep working through the drain; the endpoint goes last.
  metrics_http_.reset();
}

int RunServer(const ServerOptions& options,
              const std::function<void()>& wait_for_stop) {
  absl::StatusOr<spdlog::level::level_enum> level =
      ParseLogLevel(options.log_level);
  SetUpLogging(level.value_or(spdlog::level::info),
               ParseLogFormat(options.log_format));
  if (!level.ok()) {
    Log(spdlog::level::err, level.status().message());
    return 2;
  }
  absl::StatusOr<std::unique_ptr<HeadEyeServer>> server =
      HeadEyeServer::Start(options);
  if (!server.ok()) {
    Log(spdlog::level::err, server.status().message());
    return server.status().code() == absl::StatusCode::kInvalidArgument ? 2 : 1;
  }
  // --heap_retain_mib (server_options.h), for the whole process. ASan's
  // allocator refuses it, which only costs speed.
  const std::string heap_retain =
      options.heap_retain_mib == 0 ? "0 (glibc's defaults)"
      : RetainFreedHeap(options.heap_retain_mib)
          ? absl::StrCat(options.heap_retain_mib)
          : absl::StrCat(options.heap_retain_mib,
                         " (not applied: the allocator refused)");
  const std::string address = BoundAddress(options.listen, (*server)->port());
  const std::string security =
      options.tls_cert.empty()
          ? "insecure"
          : (options.tls_client_ca.empty() ? "TLS" : "mutual TLS");
  const std::string metrics =
      options.metrics_listen.empty()
          ? "none"
          : absl::StrCat(
                "http://",
                BoundAddress(options.metrics_listen, (*server)->metrics_port()),
                "/metrics");
  Log(spdlog::level::info,
      absl::StrCat(
          "headeye-server listening on ", address, " (", security,
          ", health grpc.health.v1",
          options.reflection ? ", reflection" : ", no reflection",
          "); metrics: ", metrics,
          "; models: ", DescribeModels((*server)->models()),
          "; max_concurrent_streams=", options.max_concurrent_streams,
          " max_calls_total=", options.max_calls_total,
          " max_receive_message_bytes=", options.max_receive_message_bytes,
          " memory_quota_mib=", options.memory_quota_mib,
          " max_threads=", options.max_threads,
          " heap_retain_mib=", heap_retain, " max_connection_idle=",
          DurationOrNever(options.max_connection_idle, "unlimited"),
          " keepalive_time=", absl::FormatDuration(options.keepalive_time),
          " keepalive_timeout=",
          absl::FormatDuration(options.keepalive_timeout), " shutdown_grace=",
          absl::FormatDuration(options.shutdown_grace), " max_connection_age=",
          DurationOrNever(options.max_connection_age, "unlimited"),
          " max_connection_age_grace=",
          absl::FormatDuration(options.max_connection_age_grace),
          " log_level=", options.log_level, " log_format=", options.log_format),
      {{"event", "start"},
       {"address", address},
       {"security", security},
       {"reflection", options.reflection ? "on" : "off"},
       {"metrics", metrics},
       {"max_concurrent_streams", options.max_concurrent_streams},
       {"max_calls_total", options.max_calls_total},
       {"max_receive_message_bytes", options.max_receive_message_bytes}});
  if (!options.port_file.empty()) {
    if (absl::Status s = WritePortFile(options.port_file, (*server)->port());
        !s.ok()) {
      Log(spdlog::level::err, s.message());
      (*server)->Shutdown(absl::ZeroDuration());
      return 1;
    }
  }

  wait_for_stop();

  const absl::Time stop_start = absl::Now();
  const int64_t in_flight = (*server)->service().streams_in_flight();
  Log(spdlog::level::info,
      absl::StrCat("stopping: health NOT_SERVING, refusing new calls; ",
                   in_flight, " streams in flight get up to ",
                   absl::FormatDuration(options.shutdown_grace), " to finish"),
      {{"event", "stopping"}, {"streams_in_flight", in_flight}});
  (*server)->Shutdown(options.shutdown_grace);
  const double ms = absl::ToDoubleMilliseconds(absl::Now() - stop_start);
  const uint64_t frames = (*server)->service().frames_generated();
  Log(spdlog::level::info,
      absl::StrCat("stopped in ", absl::StrFormat("%.1f", ms), " ms; ", frames,
                   " frames served in all"),
      {{"event", "stopped"}, {"ms", ms}, {"frames", frames}});
  server->reset();  // Reports rate-limited log lines not yet reported.
  return 0;
}

}  // namespace headeye::server
