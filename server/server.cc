// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "server/server.h"

#include <errno.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>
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
#include "grpcpp/security/tls_certificate_provider.h"
#include "grpcpp/security/tls_credentials_options.h"
#include "headeye/model/numbers.h"
#include "openssl/bio.h"
#include "openssl/evp.h"
#include "openssl/pem.h"
#include "openssl/x509.h"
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

// OK when the first certificate of `cert_pem` is the one of `key_pem`'s
// private key. The file watcher below would accept any pair and fail every
// handshake later; this keeps a wrong pair a start-up error.
absl::Status CheckKeyMatchesCertificate(const std::string& cert_pem,
                                        const std::string& key_pem) {
  BIO* cert_bio =
      BIO_new_mem_buf(cert_pem.data(), static_cast<int>(cert_pem.size()));
  X509* cert = PEM_read_bio_X509(cert_bio, nullptr, nullptr, nullptr);
  BIO_free(cert_bio);
  BIO* key_bio =
      BIO_new_mem_buf(key_pem.data(), static_cast<int>(key_pem.size()));
  EVP_PKEY* key = PEM_read_bio_PrivateKey(key_bio, nullptr, nullptr, nullptr);
  BIO_free(key_bio);
  const bool match = cert != nullptr && key != nullptr &&
                     X509_check_private_key(cert, key) == 1;
  X509_free(cert);
  EVP_PKEY_free(key);
  if (match) return absl::OkStatus();
  return absl::UnavailableError(
      "--tls_cert/--tls_key are no matching certificate and key (or not a "
      "certificate and an unencrypted private key)");
}

// The server's credentials. TLS files are read here once, so that a missing
// or non-PEM file stops the start with a clear error; from then on gRPC's
// file watcher reads them again every tls_reload_interval and hands new
// connections the new certificate, key and CA (rotation without a restart).
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeCredentials(
    const ServerOptions& options) {
  if (options.tls_cert.empty()) return grpc::InsecureServerCredentials();
  absl::StatusOr<std::string> cert = ReadPem("--tls_cert", options.tls_cert);
  if (!cert.ok()) return cert.status();
  absl::StatusOr<std::string> key = ReadPem("--tls_key", options.tls_key);
  if (!key.ok()) return key.status();
  if (absl::Status s = CheckKeyMatchesCertificate(*cert, *key); !s.ok()) {
    return s;
  }
  if (!options.tls_client_ca.empty()) {
    absl::StatusOr<std::string> ca =
        ReadPem("--tls_client_ca", options.tls_client_ca);
    if (!ca.ok()) return ca.status();
  }
  auto provider =
      std::make_shared<grpc::experimental::FileWatcherCertificateProvider>(
          options.tls_key, options.tls_cert, options.tls_client_ca,
          static_cast<unsigned int>(
              absl::ToInt64Seconds(options.tls_reload_interval)));
  grpc::experimental::TlsServerCredentialsOptions tls(provider);
  tls.watch_identity_key_cert_pairs();
  if (!options.tls_client_ca.empty()) {
    tls.watch_root_certs();
    tls.set_cert_request_type(
        GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  } else {
    tls.set_cert_request_type(GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  }
  return grpc::experimental::TlsServerCredentials(tls);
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

// accept(2) errors that mean "no descriptor or buffer now": the connection
// stays in the kernel's backlog and is taken once one is free.
bool IsResourceShortage(int error) {
  return error == EMFILE || error == ENFILE || error == ENOBUFS ||
         error == ENOMEM;
}

}  // namespace

// The server's own accept loop. gRPC 1.51's listener stops for good at the
// first accept4() error other than EAGAIN or ECONNABORTED (its on_read
// jumps to its error path and never asks for the next readable event), so
// one EMFILE under a descriptor flood would leave the server deaf after the
// flood is gone. Here the listening socket is ours: on a shortage the loop
// waits kRetry and accepts again, and each connection is handed to gRPC
// through an external connection acceptor, with the server's credentials,
// channel arguments and quota, and its peer address as usual.
class HeadEyeServer::AcceptLoop {
 public:
  static constexpr absl::Duration kRetry = absl::Milliseconds(100);

  // Binds and listens on `listen` ("host:port", port 0 picks one).
  static absl::StatusOr<std::unique_ptr<AcceptLoop>> Listen(
      const std::string& listen) {
    const size_t colon = listen.rfind(':');
    std::string host = listen.substr(0, colon);
    const std::string port = listen.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
      host = host.substr(1, host.size() - 2);
    }
    addrinfo hints = {};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
    addrinfo* found = nullptr;
    if (getaddrinfo(host.empty() ? nullptr : host.c_str(), port.c_str(), &hints,
                    &found) != 0 ||
        found == nullptr) {
      return absl::UnavailableError(absl::StrCat(
          "--listen: cannot resolve ", listen, " to a local address"));
    }
    auto loop = absl::WrapUnique(new AcceptLoop);
    for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
      const int fd =
          socket(a->ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
      if (fd < 0) continue;
      const int one = 1;
      setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
      if (bind(fd, a->ai_addr, a->ai_addrlen) == 0 &&
          listen_fd_listen(fd) == 0) {
        loop->fd_ = fd;
        break;
      }
      close(fd);
    }
    freeaddrinfo(found);
    if (loop->fd_ < 0) {
      return absl::UnavailableError(
          absl::StrCat("--listen: cannot listen on ", listen,
                       " (address in use, or not an address of this machine)"));
    }
    sockaddr_storage bound = {};
    socklen_t length = sizeof(bound);
    getsockname(loop->fd_, reinterpret_cast<sockaddr*>(&bound), &length);
    loop->port_ = ntohs(bound.ss_family == AF_INET6
                            ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                            : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
    if (pipe2(loop->stop_pipe_, O_CLOEXEC) != 0) {
      return absl::InternalError("cannot create the accept loop's pipe");
    }
    return loop;
  }

  ~AcceptLoop() {
    Stop();
    for (int fd : stop_pipe_) {
      if (fd >= 0) close(fd);
    }
  }

  int port() const { return port_; }
  uint64_t shortages() const { return shortages_.load(); }

  // Starts handing connections to `acceptor` on a thread of its own,
  // counting them in `metrics` (which must outlive Stop).
  void Run(
      std::unique_ptr<grpc::experimental::ExternalConnectionAcceptor> acceptor,
      Metrics* metrics) {
    acceptor_ = std::move(acceptor);
    metrics_ = metrics;
    thread_ = std::thread([this] { Loop(); });
  }

  // Stops accepting and closes the listening socket: new connections are
  // refused from here on. Idempotent.
  void Stop() {
    if (thread_.joinable()) {
      const char byte = 1;
      [[maybe_unused]] ssize_t n = write(stop_pipe_[1], &byte, 1);
      thread_.join();
    }
    if (fd_ >= 0) {
      close(fd_);
      fd_ = -1;
    }
  }

 private:
  AcceptLoop() = default;

  // listen(2) with the largest backlog the kernel allows (it caps the
  // value at net.core.somaxconn): connections wait there during a shortage.
  static int listen_fd_listen(int fd) { return ::listen(fd, 65535); }

  void Loop() {
    pollfd fds[2] = {{fd_, POLLIN, 0}, {stop_pipe_[0], POLLIN, 0}};
    int wait_ms = -1;
    absl::Time last_report = absl::InfinitePast();
    uint64_t unreported = 0;
    for (;;) {
      fds[0].events = wait_ms < 0 ? POLLIN : 0;
      const int ready = poll(fds, 2, wait_ms);
      if (ready < 0 && errno != EINTR) return;
      if (fds[1].revents != 0) return;
      wait_ms = -1;
      for (;;) {
        const int fd =
            accept4(fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd >= 0) {
          // gRPC's own listener turns Nagle off on what it accepts; a
          // connection handed over does not get that, and with Nagle a
          // small answer (a stream's frames, a Live tick's output) waits
          // for the client's delayed ACK, 40 ms on Linux.
          const int one = 1;
          setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof(one));
          grpc::experimental::ExternalConnectionAcceptor::
              NewConnectionParameters connection;
          connection.listener_fd = fd_;
          connection.fd = fd;
          acceptor_->HandleNewConnection(&connection);
          metrics_->ConnectionAccepted();
          continue;
        }
        const int error = errno;
        if (error == EINTR || error == ECONNABORTED) continue;
        if (IsResourceShortage(error)) {
          shortages_.fetch_add(1);
          metrics_->AcceptPostponed();
          ++unreported;
          const absl::Time now = absl::Now();
          if (now - last_report >= absl::Seconds(10)) {
            Log(spdlog::level::warn,
                absl::StrCat("accept: ", strerror(error), " (", unreported,
                             " times since the last line); connections wait "
                             "in the backlog, retried every ",
                             absl::FormatDuration(kRetry)),
                {{"event", "accept_shortage"},
                 {"error", strerror(error)},
                 {"times", unreported}});
            last_report = now;
            unreported = 0;
          }
          wait_ms = static_cast<int>(absl::ToInt64Milliseconds(kRetry));
        }
        // EAGAIN: nothing more to accept now. Anything else (the socket
        // closed under us): wait for the next event or the stop.
        break;
      }
    }
  }

  int fd_ = -1;
  int port_ = 0;
  int stop_pipe_[2] = {-1, -1};
  std::atomic<uint64_t> shortages_{0};
  std::unique_ptr<grpc::experimental::ExternalConnectionAcceptor> acceptor_;
  Metrics* metrics_ = nullptr;
  std::thread thread_;
};

namespace {

ServiceOptions ServiceOptionsFrom(const ServerOptions& options) {
  ServiceOptions service;
  service.max_calls_total = options.max_calls_total;
  service.max_calls_per_client = options.max_calls_per_client;
  service.client_metadata_key = options.client_metadata_key;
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
  absl::StatusOr<std::unique_ptr<AcceptLoop>> accept_loop =
      AcceptLoop::Listen(options.listen);
  if (!accept_loop.ok()) return accept_loop.status();
  server->accept_loop_ = *std::move(accept_loop);
  server->port_ = server->accept_loop_->port();
  grpc::ServerBuilder builder;
  std::unique_ptr<grpc::experimental::ExternalConnectionAcceptor> acceptor =
      builder.experimental().AddExternalConnectionAcceptor(
          grpc::ServerBuilder::experimental_type::ExternalConnectionType::
              FROM_FD,
          *credentials);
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
  if (server->server_ == nullptr) {
    return absl::UnavailableError(absl::StrCat(
        "--listen: cannot serve on ", options.listen,
        options.tls_cert.empty()
            ? ""
            : " (--tls_cert/--tls_key may be no matching certificate and "
              "key)"));
  }
  server->accept_loop_->Run(std::move(acceptor), &server->service_->metrics());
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

HeadEyeServer::HeadEyeServer() = default;

HeadEyeServer::~HeadEyeServer() {
  if (server_ != nullptr && !shut_down_) Shutdown(absl::ZeroDuration());
}

void HeadEyeServer::BeginDrain() {
  if (grpc::HealthCheckServiceInterface* health =
          server_->GetHealthCheckService()) {
    health->SetServingStatus(false);
  }
}

uint64_t HeadEyeServer::accept_shortages() const {
  return accept_loop_ != nullptr ? accept_loop_->shortages() : 0;
}

void HeadEyeServer::Shutdown(absl::Duration grace) {
  if (shut_down_) return;
  shut_down_ = true;
  service_->BeginShutdown();
  // First tell load balancers and probes (and Watch callers), then stop
  // accepting connections and calls; in-flight calls keep running until the
  // deadline.
  BeginDrain();
  accept_loop_->Stop();
  server_->Shutdown(
      std::chrono::system_clock::now() +
      std::chrono::milliseconds(absl::ToInt64Milliseconds(grace)));
  server_->Wait();
  // Scrapes keep working through the drain; the endpoint goes last.
  metrics_http_.reset();
}

// Raises the soft descriptor limit to the hard one: a connection costs a
// descriptor, and the soft limit (often 1024) is the first thing a
// connection flood exhausts. Returns "soft -> new (hard H)" for the log.
std::string RaiseDescriptorLimit() {
  rlimit limit = {};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return "unknown";
  const rlim_t before = limit.rlim_cur;
  if (limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &limit) != 0) limit.rlim_cur = before;
  }
  const auto show = [](rlim_t v) {
    return v == RLIM_INFINITY ? std::string("unlimited") : absl::StrCat(v);
  };
  return before == limit.rlim_cur
             ? show(limit.rlim_cur)
             : absl::StrCat(show(before), "->", show(limit.rlim_cur));
}

int RunServer(const ServerOptions& options,
              const std::function<void()>& wait_for_stop) {
  const std::string descriptor_limit = RaiseDescriptorLimit();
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
          " drain_window=", absl::FormatDuration(options.drain_window),
          " open_files_limit=", descriptor_limit,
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
  if (options.drain_window > absl::ZeroDuration()) {
    // Health first, while calls are still served: probes and balancers
    // that poll it see NOT_SERVING and move away before the listener
    // closes.
    (*server)->BeginDrain();
    Log(spdlog::level::info,
        absl::StrCat("draining: health NOT_SERVING, calls still served for "
                     "up to ",
                     absl::FormatDuration(options.drain_window)),
        {{"event", "draining"},
         {"drain_window_ms", absl::ToInt64Milliseconds(options.drain_window)}});
    const absl::Time end = stop_start + options.drain_window;
    absl::Time idle_since = absl::Now();
    while (absl::Now() < end) {
      if ((*server)->service().streams_in_flight() > 0) {
        idle_since = absl::Now();
      } else if (absl::Now() - idle_since >= kDrainIdleEnd) {
        break;
      }
      absl::SleepFor(absl::Milliseconds(10));
    }
  }
  const int64_t in_flight = (*server)->service().streams_in_flight();
  Log(spdlog::level::info,
      absl::StrCat("stopping: health NOT_SERVING, refusing new calls; ",
                   in_flight, " streams in flight get up to ",
                   absl::FormatDuration(options.shutdown_grace), " to finish"),
      {{"event", "stopping"}, {"streams_in_flight", in_flight}});
  (*server)->Shutdown(options.shutdown_grace);
  const double ms = absl::ToDoubleMilliseconds(absl::Now() - stop_start);
  const uint64_t frames = (*server)->service().frames_generated();
  const uint64_t shortages = (*server)->accept_shortages();
  Log(spdlog::level::info,
      absl::StrCat("stopped in ", absl::StrFormat("%.1f", ms), " ms; ", frames,
                   " frames served in all; ", shortages,
                   " accepts postponed for want of a descriptor"),
      {{"event", "stopped"},
       {"ms", ms},
       {"frames", frames},
       {"accept_shortages", shortages}});
  server->reset();  // Reports rate-limited log lines not yet reported.
  return 0;
}

}  // namespace headeye::server
