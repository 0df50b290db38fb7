// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye::client: one interface to the gaze-shift model, whether it runs in
// this process (MakeLocalClient, no network hop) or in a headeye-server
// (MakeRemoteClient in remote.h). Both give the same frames and plans for the
// same request, bit for bit, so a game backend can switch between them (or
// test against the local one) without changing anything else.

#ifndef HEADEYE_CLIENT_CLIENT_H_
#define HEADEYE_CLIENT_CLIENT_H_

#include <cstdint>
#include <functional>
#include <memory>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye::client {

// Receives frames in index order; a non-OK return stops the stream and is
// returned by Client::Synthesize.
using FrameSink = std::function<absl::Status(const Frame&)>;

class Client {
 public:
  virtual ~Client() = default;

  // Streams frames [start_frame, N) of `request` to `sink`, in index order,
  // each exactly once (a remote client resumes broken streams itself).
  // Errors: INVALID_ARGUMENT naming the contract field (angle_deg,
  // display_time_s, fps, mode) and its range, OUT_OF_RANGE naming N for
  // start_frame >= N; a remote client also returns the call's gRPC status
  // (UNAVAILABLE, DEADLINE_EXCEEDED, ...). The field at fault rides as the
  // status payload kFieldPayloadUrl (read it with InvalidField()).
  virtual absl::Status Synthesize(const GazeRequest& request,
                                  uint32_t start_frame,
                                  const FrameSink& sink) = 0;

  // The plan Synthesize would sample (timeline, parameters, N). Same
  // INVALID_ARGUMENT errors as Synthesize.
  virtual absl::StatusOr<GazePlan> Plan(const GazeRequest& request) = 0;

  // Streams frames [start_frame, N) of the gaze script `script` to `sink`,
  // in index order, each exactly once (a remote client resumes a broken
  // stream at the next frame it is missing, as Synthesize does; the frames
  // are the same for any chunking, so the chunks the server sends are not
  // visible here). Frames are those of EvaluateScriptFrame bit for bit.
  // Errors: INVALID_ARGUMENT naming the field path (e.g.
  // "targets[3].pitch_deg", "start.eye_yaw_deg", "end_time_s", "fps"),
  // OUT_OF_RANGE naming N for start_frame >= N, and for a remote client the
  // call's gRPC status. The script runs on the client's model (a local
  // client's tables; for a remote client, RemoteOptions::model on the
  // server).
  virtual absl::Status SynthesizeScript(const GazeScript& script,
                                        uint32_t start_frame,
                                        const FrameSink& sink) = 0;
};

// The model in this process with `tables` (the paper's by default), which
// must outlive the client. Never fails for a valid request; frames cost about
// 30 ns each (docs/performance.md).
std::unique_ptr<Client> MakeLocalClient(
    const ModelTables& tables = DefaultModelTables());

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_CLIENT_H_
