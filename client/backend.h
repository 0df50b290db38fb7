// Copyright 2026 The headeye Authors.
//
// Where the CLI's frames come from. The in-process model (--local) and the
// gRPC server are two back ends of the same commands, so everything after
// the back end (formats, files, errors) is shared and the two give the same
// bytes for the same request.

#ifndef HEADEYE_CLIENT_BACKEND_H_
#define HEADEYE_CLIENT_BACKEND_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"

namespace headeye::client {

// Receives frames in index order; a non-OK return stops the stream and is
// returned by Backend::Synthesize.
using FrameSink = std::function<absl::Status(const Frame&)>;

class Backend {
 public:
  virtual ~Backend() = default;

  // Streams frames [start_frame, N) of `request` to `sink`, in order, each
  // exactly once. Errors: INVALID_ARGUMENT for a bad request, OUT_OF_RANGE
  // for start_frame >= N, and for a remote back end the call's gRPC status.
  virtual absl::Status Synthesize(const GazeRequest& request,
                                  uint32_t start_frame,
                                  const FrameSink& sink) = 0;

  // The plan Synthesize would sample.
  virtual absl::StatusOr<GazePlan> Plan(const GazeRequest& request) = 0;
};

// The model in-process, with the default tables.
std::unique_ptr<Backend> MakeLocalBackend();

// How the CLI reaches a headeye-server.
struct RemoteOptions {
  // gRPC target: "host:port", "dns:///name:port", or a list such as
  // "ipv4:127.0.0.1:50051,127.0.0.1:50052" (balanced round_robin).
  std::string target = "127.0.0.1:50051";
  // Deadline of each call (each attempt of a resumed stream gets its own).
  absl::Duration deadline = absl::Seconds(30);
  // Reconnect attempts after a stream breaks with UNAVAILABLE, >= 0; each
  // resumes at the next frame not yet delivered.
  int max_retries = 5;
  // First backoff before a retry, doubled each retry up to 2 s.
  absl::Duration initial_backoff = absl::Milliseconds(100);
};

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_BACKEND_H_
