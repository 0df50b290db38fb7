// Copyright 2026 The headeye Authors.
//
// The headeye.v1.HeadEyeService implementation: a thin adapter over the
// model (proto -> model types, MakeGazePlan / EvaluateFrame, model ->
// proto, wire::ToGrpcStatus), on gRPC's callback API so that no thread
// blocks on a slow client.

#ifndef HEADEYE_SERVER_SERVICE_H_
#define HEADEYE_SERVER_SERVICE_H_

#include <atomic>
#include <cstdint>

#include "grpcpp/grpcpp.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.grpc.pb.h"

namespace headeye::server {

class HeadEyeServiceImpl final : public v1::HeadEyeService::CallbackService {
 public:
  // `tables` must be valid (ValidateModelTables) and outlive the service.
  explicit HeadEyeServiceImpl(const ModelTables& tables = DefaultModelTables());

  // Streams frames [start_frame, N): initial metadata first, then one frame
  // per write, the next frame evaluated only when the previous write has
  // completed (so flow control holds the server to one write buffer, and a
  // cancel or a passed deadline stops the generation at the next frame).
  // Writes are coalesced with buffer_hint except the last, which is sent
  // with the status (StartWriteAndFinish).
  grpc::ServerWriteReactor<v1::HeadEyeFrame>* Synthesize(
      grpc::CallbackServerContext* context,
      const v1::GazeRequest* request) override;

  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext* context,
                                 const v1::GazeRequest* request,
                                 v1::GazePlan* response) override;

  // Frames evaluated and handed to gRPC since the service was made, over
  // all calls: what a test or the bench reads to see generation stop.
  uint64_t frames_generated() const {
    return frames_generated_.load(std::memory_order_relaxed);
  }
  // Synthesize calls not yet done (OnDone not yet run).
  int64_t streams_in_flight() const {
    return streams_in_flight_.load(std::memory_order_relaxed);
  }

 private:
  class FrameStream;

  const ModelTables& tables_;
  std::atomic<uint64_t> next_call_id_{1};
  std::atomic<uint64_t> frames_generated_{0};
  std::atomic<int64_t> streams_in_flight_{0};
};

}  // namespace headeye::server

#endif  // HEADEYE_SERVER_SERVICE_H_
