// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye_consumer TARGET: what a game backend does with the installed
// libraries. It evaluates the paper's case in-process (headeye::model),
// streams the same clip from the server at TARGET (headeye::client) and
// checks every frame is bit-identical, asks the server for the plan through
// the raw headeye.v1 stub (headeye::proto), loads the paper's model file
// back into tables (headeye::model_file), draws the curves to an SVG in
// memory (headeye::plot) and writes the remote clip as CSV on stdout
// (headeye::export). Exit 0 only if all of it worked.

#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>
#include <vector>

#include "grpcpp/grpcpp.h"
#include "headeye/client/client.h"
#include "headeye/client/remote.h"
#include "headeye/export/frame_writer.h"
#include "headeye/model/frame.h"
#include "headeye/model/plan.h"
#include "headeye/plot/plot.h"
#include "headeye/proto/model_file.h"
#include "headeye/v1/headeye.grpc.pb.h"

namespace {

int Fail(const std::string& what) {
  std::cerr << "headeye_consumer: " << what << "\n";
  return 1;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return Fail("usage: headeye_consumer HOST:PORT");
  headeye::GazeRequest request;
  request.angle_deg = 55;
  request.display_time_s = 2.0;
  request.fps = 60;
  request.mode = headeye::SynthesisMode::kPaper;

  absl::StatusOr<headeye::GazePlan> plan = headeye::MakeGazePlan(request);
  if (!plan.ok()) return Fail(plan.status().ToString());
  // In-process, between frames: the paper's figure 9 ends at 54.12 deg.
  const headeye::Frame end = headeye::EvaluateAt(*plan, plan->end_time_s);
  if (std::abs(end.gaze_yaw_deg - 54.12) > 1e-9) return Fail("final gaze");

  headeye::client::RemoteOptions options;
  options.target = argv[1];
  absl::StatusOr<std::unique_ptr<headeye::client::Client>> remote =
      headeye::client::MakeRemoteClient(options);
  if (!remote.ok()) return Fail(remote.status().ToString());
  std::vector<headeye::Frame> frames;
  absl::Status streamed =
      (*remote)->Synthesize(request, 0, [&frames](const headeye::Frame& frame) {
        frames.push_back(frame);
        return absl::OkStatus();
      });
  if (!streamed.ok()) return Fail(streamed.ToString());
  if (frames.size() != plan->frame_count) return Fail("frame count");
  for (const headeye::Frame& f : frames) {
    const headeye::Frame local = headeye::EvaluateFrame(*plan, f.index);
    if (!SameBits(f.head_yaw_deg, local.head_yaw_deg) ||
        !SameBits(f.eye_yaw_deg, local.eye_yaw_deg) ||
        !SameBits(f.gaze_yaw_deg, local.gaze_yaw_deg) ||
        f.eye_phase != local.eye_phase) {
      return Fail("remote frame differs from the local one");
    }
  }

  // The raw stub, as a client in any language would use the .proto.
  auto stub = headeye::v1::HeadEyeService::NewStub(
      grpc::CreateChannel(argv[1], grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  headeye::v1::GazeRequest wire_request;
  wire_request.set_angle_deg(55);
  wire_request.set_display_time_s(2.0);
  wire_request.set_fps(60);
  wire_request.set_mode(headeye::v1::SYNTHESIS_MODE_PAPER);
  headeye::v1::GazePlan wire_plan;
  grpc::Status status = stub->Plan(&context, wire_request, &wire_plan);
  if (!status.ok()) return Fail("Plan: " + status.error_message());
  if (wire_plan.frame_count() != plan->frame_count) return Fail("Plan N");

  // The model file library, by its installed header path.
  absl::StatusOr<headeye::ModelTables> tables =
      headeye::ModelTablesFromFile(headeye::PaperModelFile());
  if (!tables.ok()) return Fail(tables.status().ToString());
  if (headeye::Sha256Hex("").size() != 64) return Fail("SHA-256");

  headeye::plot::PlotCurves curves{*plan, frames};
  std::ostringstream svg;
  absl::Status drawn = headeye::plot::RenderPlot(
      {curves}, {}, headeye::plot::PlotImageFormat::kSvg, &svg);
  if (!drawn.ok() || svg.str().find("<svg") == std::string::npos) {
    return Fail("plot");
  }

  absl::StatusOr<std::unique_ptr<headeye::exporter::FrameWriter>> writer =
      headeye::exporter::MakeFrameWriter("csv", &std::cout);
  if (!writer.ok()) return Fail(writer.status().ToString());
  if (!(*writer)->Begin(request).ok()) return Fail("Begin");
  for (const headeye::Frame& f : frames) {
    if (!(*writer)->Write(f).ok()) return Fail("Write");
  }
  if (!(*writer)->Finish().ok()) return Fail("Finish");
  return 0;
}
