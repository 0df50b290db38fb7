// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include <algorithm>
#include <array>
#include <utility>

#include "absl/types/span.h"
#include "headeye/client/client.h"
#include "headeye/model/clip.h"

namespace headeye::client {
namespace {

// Frames evaluated per block: enough to amortise the call, small enough to
// stay in cache (a Frame is under 100 bytes).
constexpr uint32_t kBlockFrames = 256;

class LocalClient final : public Client {
 public:
  explicit LocalClient(const ModelTables& tables) : tables_(tables) {}

  absl::Status SynthesizeClip(const ClipSource& source, uint32_t start_frame,
                              const FrameSink& sink) override {
    absl::StatusOr<Clip> clip = MakeClip(source);
    if (!clip.ok()) return clip.status();
    if (absl::Status s = clip->CheckStartFrame(start_frame); !s.ok()) return s;
    std::array<Frame, kBlockFrames> block;
    for (uint32_t first = start_frame; first < clip->frame_count();) {
      const uint32_t n = std::min(kBlockFrames, clip->frame_count() - first);
      clip->Evaluate(first, absl::MakeSpan(block.data(), n));
      for (uint32_t k = 0; k < n; ++k) {
        if (absl::Status s = sink(block[k]); !s.ok()) return s;
      }
      first += n;
    }
    return absl::OkStatus();
  }

  absl::StatusOr<GazePlan> Plan(const GazeRequest& request) override {
    absl::StatusOr<Clip> clip = Clip::MakeShift(request, tables_);
    if (!clip.ok()) return clip.status();
    return *clip->plan();
  }

 private:
  absl::StatusOr<Clip> MakeClip(const ClipSource& source) const {
    if (const GazeRequest* request = std::get_if<GazeRequest>(&source)) {
      return Clip::MakeShift(*request, tables_);
    }
    return Clip::Make(std::get<GazeScript>(source), tables_);
  }

  const ModelTables& tables_;
};

}  // namespace

ChannelSet ChannelsOf(const ClipSource& source) {
  if (std::holds_alternative<GazeRequest>(source)) return ChannelSet{};
  return ScriptChannels(std::get<GazeScript>(source));
}

std::unique_ptr<Client> MakeLocalClient(const ModelTables& tables) {
  return std::make_unique<LocalClient>(tables);
}

}  // namespace headeye::client
