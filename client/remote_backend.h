// Copyright 2026 The headeye Authors.
//
// The CLI's remote back end: the same Backend interface as --local, served
// by a headeye-server over gRPC. Frames and plans cross the wire exactly
// (doubles bit for bit), so the CLI's output is the same bytes in both
// modes.

#ifndef HEADEYE_CLIENT_REMOTE_BACKEND_H_
#define HEADEYE_CLIENT_REMOTE_BACKEND_H_

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/backend.h"
#include "grpcpp/grpcpp.h"

namespace headeye::client {

// The channel the CLI uses for `options.target`: insecure, round_robin over
// every address the target resolves to, and reconnect backoff starting at
// options.initial_backoff (at most 2 s) so a restarted server is found
// again quickly.
std::shared_ptr<grpc::Channel> MakeChannel(const RemoteOptions& options);

// A back end calling the server at options.target. Every call (every
// attempt of a resumed stream) has the deadline options.deadline.
//
// Synthesize resumes a stream that breaks with UNAVAILABLE (server
// restarted, connection lost): after a backoff (options.initial_backoff,
// doubled per retry up to 2 s) it calls again with start_frame = the next
// frame not yet delivered, so the sink sees every frame exactly once, in
// order. options.max_retries bounds the consecutive attempts that deliver
// no frame; an attempt that delivers frames resets the count and backoff.
// Plan retries UNAVAILABLE the same way. Other errors return at once, with
// the server's code and message (and the field payload, request.h, when the
// server named a field).
//
// INVALID_ARGUMENT naming --target when the options are unusable (empty
// target, negative retries, non-positive deadline).
absl::StatusOr<std::unique_ptr<Backend>> MakeRemoteBackend(
    const RemoteOptions& options);

// Same, on an existing channel (tests, the bench).
std::unique_ptr<Backend> MakeRemoteBackend(
    std::shared_ptr<grpc::Channel> channel, const RemoteOptions& options);

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_REMOTE_BACKEND_H_
