// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye::client::LiveSession: many characters driven by the game's clock
// (the Live RPC; docs/live.md), in this process (MakeLocalLiveSession) or
// on a headeye-server (MakeRemoteLiveSession), with the same frames bit for
// bit. Changes are queued and go out with the next Advance, which answers
// with every frame that became due, per character:
//
//   auto session = headeye::client::MakeLocalLiveSession();
//   session->Add(7, /*start_s=*/0.0, script);      // targets may be empty
//   session->LookAt(7, {.onset_s = 0.5, .yaw_deg = 30});
//   absl::Status s = session->Advance(1.0 / 60, [](uint32_t id,
//       absl::Span<const headeye::Frame> frames) { ... });
//
// Any error ends the session; the frames delivered before it stay valid.
// A remote session is one stream: when the connection breaks (UNAVAILABLE,
// or the server shutting down) the session is lost, and the server keeps
// nothing of it. Rebuild replays the inputs sent so far (history()) into a
// new session, which regenerates every frame and delivers only those past
// what the old one delivered, so the frames continue exactly.
//
// Not thread-safe: one thread drives a session.

#ifndef HEADEYE_CLIENT_LIVE_H_
#define HEADEYE_CLIENT_LIVE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "grpcpp/channel.h"
#include "headeye/behaviour/live.h"
#include "headeye/client/remote.h"
#include "headeye/model/frame.h"
#include "headeye/model/live.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"

namespace headeye::client {

// Receives one character's new frames (consecutive, continuing its
// previous ones); the span lives until it returns.
using LiveFrameSink =
    std::function<void(uint32_t id, absl::Span<const Frame> frames)>;

class LiveSession {
 public:
  virtual ~LiveSession() = default;

  // Queue a change for the next Advance. `model` names a server-side model
  // for a remote session ("" = "paper"); a local session's characters use
  // its tables and refuse any other name at Advance (NOT_FOUND naming
  // "add[i].script.model").
  void Add(uint32_t id, double start_s, const GazeScript& script,
           const std::string& model = "");
  // A new target for character `id`, onset_s on its own clock (ending its
  // conversation at onset_s, if one runs).
  void LookAt(uint32_t id, const GazeTarget& target);
  // A conversation turn of character `id` (headeye/behaviour/live.h).
  void StartTurn(uint32_t id, const LiveTurn& turn);
  // Any event as it is (exactly one of target and turn, else the Advance
  // is refused naming "events[i]").
  void Send(const LiveBehaviourEvent& event);
  void Remove(uint32_t id);

  // Sends the queued changes with the clock at `clock_s` and delivers the
  // frames that became due to `sink`, in increasing id. Errors: the
  // session's (INVALID_ARGUMENT or RESOURCE_EXHAUSTED naming the input's
  // field, e.g. "events[0].target.onset_s", as kFieldPayloadUrl), and for a
  // remote session the call's gRPC status. After an error the session is
  // over: every further Advance returns FAILED_PRECONDITION.
  absl::Status Advance(double clock_s, const LiveFrameSink& sink);

  // Ends a session that has not failed; a remote one half-closes its stream
  // and returns the server's status.
  virtual absl::Status Close() = 0;

  // Every input this session sent, in order, each with its add[i]'s model
  // names: the queued changes and the clock of each Advance, the last one
  // possibly unanswered (answered_all() false).
  const std::vector<LiveBehaviourInput>& history() const { return history_; }
  const std::vector<std::vector<std::string>>& history_models() const {
    return history_models_;
  }
  bool answered_all() const { return answered_all_; }
  // Why the session ended; OK while it runs.
  const absl::Status& failure() const { return failed_; }

  // Rebuilds `old`, a session lost with its connection, in this new one
  // (no Advance yet): replays the inputs `old` had answers for, whose
  // frames were delivered already and are not delivered again, then, if
  // `old` failed waiting for an answer for a reason not its input's
  // (anything but INVALID_ARGUMENT, RESOURCE_EXHAUSTED, NOT_FOUND), that
  // input, delivering its frames to `sink`. The frames then continue
  // exactly where `old`'s stopped; queued changes of `old` are not
  // carried over. Costs the whole history's frames again.
  absl::Status Rebuild(const LiveSession& old, const LiveFrameSink& sink);

 protected:
  // Sends `input` (with `models`, add[i]'s model names) and delivers the
  // answer to `sink`.
  virtual absl::Status Exchange(const LiveBehaviourInput& input,
                                const std::vector<std::string>& models,
                                const LiveFrameSink& sink) = 0;

 private:
  absl::Status failed_;
  LiveBehaviourInput pending_;
  std::vector<std::string> pending_models_;
  std::vector<LiveBehaviourInput> history_;
  std::vector<std::vector<std::string>> history_models_;
  bool answered_all_ = true;
};

// A session in this process on `tables`, which must outlive it.
std::unique_ptr<LiveSession> MakeLocalLiveSession(
    const ModelTables& tables = DefaultModelTables());

// A session on the server of `options` (target, TLS, and its deadline,
// which bounds the wait to connect at the first Advance). The stream itself
// has no deadline, a session lasting as long as the game; retries do not
// apply: a session that breaks is lost (Rebuild it).
absl::StatusOr<std::unique_ptr<LiveSession>> MakeRemoteLiveSession(
    const RemoteOptions& options);
std::unique_ptr<LiveSession> MakeRemoteLiveSession(
    std::shared_ptr<grpc::Channel> channel, const RemoteOptions& options);

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_LIVE_H_
