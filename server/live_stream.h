// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// LiveStream: the reactor of the Live RPC, a bidirectional stream that
// holds one LiveBehaviourSession (headeye/behaviour/live.h: the model's
// LiveSession with conversation turns). It keeps ClipStream's rules
// (clip_stream.h), read and write taking turns:
//  - the initial metadata goes out first and alone;
//  - exactly one operation (initial metadata, a read or a write) is
//    outstanding from the start until Finish, so the reactions run one
//    after another and every path ends in Finish;
//  - the next LiveInput is read only once the answer to the previous one
//    has been written, so a client that stops reading stops the session
//    (flow control holds the server to one input and one answer), and a
//    cancel or a passed deadline ends it at the next operation;
//  - the stall watchdog looks after the stream while a write is
//    outstanding (a session waiting for its client's next input is not
//    stalled);
//  - once the server begins to shut down, the input being read is still
//    answered, then the session ends with UNAVAILABLE (the client rebuilds
//    it elsewhere).
// Only service.cc includes this header.

#ifndef HEADEYE_SERVER_LIVE_STREAM_H_
#define HEADEYE_SERVER_LIVE_STREAM_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "grpcpp/grpcpp.h"
#include "headeye/behaviour/live.h"
#include "proto/live_wire.h"
#include "server/service.h"

namespace headeye::server {

class LiveStream final
    : public grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer> {
 public:
  LiveStream(HeadEyeServiceImpl* service, grpc::CallbackServerContext* context);

  // Admits the call and starts it (or ends it, refused).
  void Start();

  void OnSendInitialMetadataDone(bool ok) override;
  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnDone() override;

 private:
  // Parses, applies and answers the input just read.
  void Answer();
  // Ends the call with `status` (the session's or the input's error, or a
  // refusal before the session began).
  void FinishWith(const absl::Status& status);
  void EndEarly();
  // Gives the client's slot back (once), before the call's last operation
  // starts: the client may begin its next call as soon as it has the status.
  void ReleaseSlot();
  void Read();

  HeadEyeServiceImpl* const service_;
  grpc::CallbackServerContext* const context_;
  const uint64_t id_;
  const std::string peer_;
  const absl::Time start_time_;
  const absl::Time connection_first_seen_;
  std::string client_;
  bool admitted_ = false;  // Holds a slot of client_'s until ReleaseSlot.
  HeadEyeServiceImpl::StreamWatch watch_{context_};
  bool watched_ = false;
  std::string ended_by_ = "server";
  LiveBehaviourSession session_;
  grpc::ByteBuffer in_;
  grpc::ByteBuffer out_;
  wire::LiveOutputEncoder encoder_;
  uint64_t inputs_ = 0;
  uint64_t frames_ = 0;
  uint64_t events_ = 0;
  int64_t characters_ = 0;  // Counted in the metrics' gauge.
  uint32_t writing_frames_ = 0;
  bool first_delivered_ = false;
  absl::Status outcome_;
};

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_LIVE_STREAM_H_
