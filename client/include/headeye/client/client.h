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
#include <variant>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye::client {

// Receives frames in index order; a non-OK return stops the stream and is
// returned by the call that streamed them.
using FrameSink = std::function<absl::Status(const Frame&)>;

// What a clip is made from: one gaze shift (a one-target clip, the channel
// set of Clip::MakeShift) or a gaze script (Clip::Make). Either way the
// frames are those of headeye::Clip bit for bit.
using ClipSource = std::variant<GazeRequest, GazeScript>;

// The channels a clip made from `source` carries (headeye/model/clip.h):
// none beyond the seven for a single shift, all three for a script.
ChannelSet ChannelsOf(const ClipSource& source);

// Thread safety: a Client may be shared by any number of threads, each call
// independent of the others (its own stream, resume state and deadline);
// the sink of a call runs on the calling thread. Destroy a client only
// after its calls have returned.
class Client {
 public:
  virtual ~Client() = default;

  // The one synthesis path: streams frames [start_frame, N) of the clip
  // made from `source` to `sink`, in index order, each exactly once (a
  // remote client resumes a broken stream at the next frame it is missing;
  // the server's chunking is not visible here).
  // Errors: INVALID_ARGUMENT naming the field and its range (a request's
  // angle_deg, display_time_s, fps, mode; a script's path such as
  // "targets[3].pitch_deg", "start.eye_yaw_deg", "end_time_s"), OUT_OF_RANGE
  // naming N for start_frame >= N; a remote client also returns the call's
  // gRPC status (UNAVAILABLE, DEADLINE_EXCEEDED, ...). The field at fault
  // rides as the status payload kFieldPayloadUrl (read it with
  // InvalidField()). The clip runs on the client's model (a local client's
  // tables; for a remote client RemoteOptions::model on the server).
  virtual absl::Status SynthesizeClip(const ClipSource& source,
                                      uint32_t start_frame,
                                      const FrameSink& sink) = 0;

  // The plan of the single shift `request` (timeline, parameters, N), what
  // Synthesize samples. Same INVALID_ARGUMENT errors as Synthesize.
  virtual absl::StatusOr<GazePlan> Plan(const GazeRequest& request) = 0;

  // SynthesizeClip of one gaze shift.
  absl::Status Synthesize(const GazeRequest& request, uint32_t start_frame,
                          const FrameSink& sink) {
    return SynthesizeClip(request, start_frame, sink);
  }
  // SynthesizeClip of a gaze script.
  absl::Status SynthesizeScript(const GazeScript& script, uint32_t start_frame,
                                const FrameSink& sink) {
    return SynthesizeClip(script, start_frame, sink);
  }
};

// The model in this process with `tables` (the paper's by default), which
// must outlive the client. Each call makes its headeye::Clip and evaluates
// it by index in blocks, so no call buffers its clip (up to 3.6 M frames).
// Never fails for a valid request.
std::unique_ptr<Client> MakeLocalClient(
    const ModelTables& tables = DefaultModelTables());

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_CLIENT_H_
