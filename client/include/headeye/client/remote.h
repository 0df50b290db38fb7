// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// A Client (client.h) served by a headeye-server over gRPC. Frames and plans
// cross the wire exactly (doubles bit for bit), so a remote client gives the
// same values as MakeLocalClient for the same request.

#ifndef HEADEYE_CLIENT_REMOTE_H_
#define HEADEYE_CLIENT_REMOTE_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "grpcpp/channel.h"
#include "headeye/client/client.h"

namespace headeye::client {

// How to reach a headeye-server. The names of the members are the names
// errors use (the status payload kFieldPayloadUrl of headeye/model/request.h
// carries them), so a front end can point at its own spelling.
struct RemoteOptions {
  // gRPC target: "host:port", "dns:///name:port", or a list such as
  // "ipv4:127.0.0.1:50051,127.0.0.1:50052" (balanced round_robin). Required.
  std::string target = "127.0.0.1:50051";
  // Deadline of each attempt of a call, finite and > 0: an attempt first
  // waits for the channel to connect (a server that is restarting, or not
  // up yet, is waited for), then makes the call, both within this one
  // deadline; a resumed stream's next attempt gets a fresh one. An attempt
  // that cannot connect in time ends UNAVAILABLE "could not connect to
  // <target> within the deadline of <deadline>: <gRPC's reason for the
  // last connection attempt>" (one line), which counts as a retry.
  absl::Duration deadline = absl::Seconds(30);
  // Attempts in a row without progress after an attempt fails with
  // UNAVAILABLE (server restarted, connection lost, could not connect within
  // the deadline), >= 0; 0 = one attempt only. Each attempt resumes at the
  // next frame not yet delivered, and an attempt that delivers a frame
  // resets the count. So a server that never comes up fails a call after
  // (max_retries + 1) x deadline plus the backoffs.
  int max_retries = 5;
  // The pause before the first retry, > 0. Before retry k (k = 1, 2, ...,
  // counted from the last progress) the client sleeps
  // min(initial_backoff x 2^(k-1), max(2 s, initial_backoff)) x U, U
  // uniform in [0.8, 1.2): +-20 % jitter, so that clients which lost the
  // same server at once do not retry in step while the mean stays the
  // doubling schedule (client/retry_backoff.h). Progress resets it.
  absl::Duration initial_backoff = absl::Milliseconds(100);
  // TLS: a PEM CA bundle to verify the server with; empty = plaintext.
  // With tls_cert and tls_key (PEM, both or neither) the client presents
  // that certificate (for a server with --tls_client_ca, mutual TLS).
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
  // The server-side model every Synthesize and Plan call of this client
  // evaluates, by the name the server loaded it under (headeye-server
  // --model NAME=FILE; ListModels lists them); "" = "paper", the built-in
  // tables. The model is a property of the connection's use rather than
  // of one request (GazeRequest describes the gaze shift only, and a local
  // client gets its model from MakeLocalClient's tables), so it lives
  // here. A name the server has not loaded makes every call NOT_FOUND
  // naming it, with the field payload "model".
  std::string model;
};

// Option names used in errors (and as the kFieldPayloadUrl payload).
inline constexpr char kTargetOption[] = "target";
inline constexpr char kDeadlineOption[] = "deadline";
inline constexpr char kMaxRetriesOption[] = "max_retries";
inline constexpr char kInitialBackoffOption[] = "initial_backoff";
inline constexpr char kTlsCaOption[] = "tls_ca";
inline constexpr char kTlsCertOption[] = "tls_cert";
inline constexpr char kTlsKeyOption[] = "tls_key";
inline constexpr char kModelOption[] = "model";

// OK, or INVALID_ARGUMENT naming the first unusable option (empty target,
// non-positive or infinite deadline, negative max_retries, non-positive
// initial_backoff, a TLS file that cannot be read or holds no PEM block,
// tls_cert without tls_key or either without tls_ca) with the option as the
// status payload.
absl::Status ValidateRemoteOptions(const RemoteOptions& options);

// The channel a remote client uses for `options.target`: plaintext, or TLS
// with options.tls_* (files read here; ValidateRemoteOptions first),
// round_robin over every address the target resolves to, and gRPC's
// reconnect backoff starting at options.initial_backoff (1 ms to 2 s) and
// growing (x1.6, +-20 %) to at most 2 s, so that a restarted server is
// found again within about 2.4 s of coming up, however long it was down.
std::shared_ptr<grpc::Channel> MakeChannel(const RemoteOptions& options);

// A client calling the server at options.target (after
// ValidateRemoteOptions). Every attempt of every call (Synthesize,
// SynthesizeScript, Plan, ListModels) waits for the channel to connect
// within its deadline instead of failing at once while the server is down
// or restarting. Synthesize and SynthesizeScript resume a stream that
// breaks with UNAVAILABLE (server restarted, connection lost): after the
// backoff they call again with start_frame = the next frame not yet
// delivered, so the sink sees every frame exactly once, in order. Plan and
// ListModels retry UNAVAILABLE the same way. A CANCELLED the client did not
// cause (a server shutting down cancels calls that were just arriving) is
// reported as UNAVAILABLE, "the server or the connection cancelled the
// call ...", and retried like it. Other errors return at once
// with the server's code, message and (when the server named one) field
// payload. The deadline is per attempt: a stream it cuts after the attempt
// delivered frames (a long clip, or a sink slower than the deadline allows)
// goes on at once from the next frame, so a slow consumer still gets the
// whole clip; DEADLINE_EXCEEDED from an attempt that delivered nothing, or
// from Plan and ListModels, ends the call. CheckHealth (health.h) is the
// exception that does not wait: a probe reports what it sees.
absl::StatusOr<std::unique_ptr<Client>> MakeRemoteClient(
    const RemoteOptions& options);

// Same, on an existing channel (tests, benchmarks, custom credentials).
std::unique_ptr<Client> MakeRemoteClient(std::shared_ptr<grpc::Channel> channel,
                                         const RemoteOptions& options);

// One model a server serves (headeye.v1.ModelInfo).
struct ModelInfo {
  // What RemoteOptions::model takes; never empty.
  std::string name;
  // SHA-256 of the model file's bytes, 64 lowercase hex digits (as
  // sha256sum prints it); "" for the built-in "paper".
  std::string content_sha256;
  // The model file's description; may be empty.
  std::string description;
};

// The models the server at options.target serves: "paper" first, then
// those loaded with --model in their order. options.model is not used.
// Retries UNAVAILABLE like Plan; INVALID_ARGUMENT for unusable options
// (ValidateRemoteOptions).
absl::StatusOr<std::vector<ModelInfo>> ListModels(const RemoteOptions& options);
// Same, on an existing channel.
absl::StatusOr<std::vector<ModelInfo>> ListModels(
    std::shared_ptr<grpc::Channel> channel, const RemoteOptions& options);

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_REMOTE_H_
