// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/plot_command.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "common/atomic_file.h"
#include "headeye/model/numbers.h"
#ifdef HEADEYE_HAVE_PLOT
#include "headeye/plot/plot.h"
#endif

namespace headeye::cli {

absl::StatusOr<PlotCommandOptions> PlotOptionsFrom(const CliOptions& options,
                                                   const ModelChoice& model) {
  PlotCommandOptions plot;
  plot.out = options.out;
  plot.velocity = options.velocity;
  plot.model = model;
  if (!options.script_path.empty()) {
    absl::StatusOr<ScriptOverrides> overrides = ScriptOverridesFrom(options);
    if (!overrides.ok()) return overrides.status();
    plot.script_path = options.script_path;
    plot.overrides = *overrides;
  } else {
    absl::StatusOr<GazeRequest> request = BuildRequest(options.request);
    if (!request.ok()) return request.status();
    plot.compare_modes = options.compare_modes;
    plot.start_frame = options.request.start_frame;
    plot.requests = {*request};
    if (options.compare_modes) {
      plot.requests.assign(3, *request);
      plot.requests[0].mode = SynthesisMode::kGazeLocked;
      plot.requests[1].mode = SynthesisMode::kPaper;
      plot.requests[2].mode = SynthesisMode::kNatural;
    }
  }
  if (plot.out.empty()) {
    return absl::InvalidArgumentError(
        "--out: required for plot (FILE.svg or FILE.png)");
  }
  return plot;
}

#ifdef HEADEYE_HAVE_PLOT
namespace {

// The frames of `clip` from `client`, for a panel.
absl::StatusOr<std::vector<Frame>> FetchFrames(Client& client,
                                               const ClipInput& clip) {
  std::vector<Frame> frames;
  absl::Status streamed = StreamClip(client, clip, [&frames](const Frame& f) {
    frames.push_back(f);
    return absl::OkStatus();
  });
  if (!streamed.ok()) return streamed;
  return frames;
}

// A single shift's panel: its plan (the phases' exact times) and frames.
absl::StatusOr<plot::PlotCurves> ShiftPanel(Client& client,
                                            const GazeRequest& request,
                                            uint32_t start_frame) {
  plot::PlotCurves curves;
  absl::StatusOr<GazePlan> plan = client.Plan(request);
  if (!plan.ok()) return WithFlag(plan.status());
  curves.plan = *std::move(plan);
  absl::StatusOr<std::vector<Frame>> frames =
      FetchFrames(client, ShiftClip(request, start_frame));
  if (!frames.ok()) return frames.status();
  curves.frames = *std::move(frames);
  return curves;
}

}  // namespace

absl::Status RunPlot(const PlotCommandOptions& options, Client& client,
                     const CommandEnv& env) {
  absl::StatusOr<plot::PlotImageFormat> format =
      plot::PlotFormatForPath(options.out);
  if (!format.ok()) return OutError(format.status());
  std::vector<plot::PlotCurves> panels;
  plot::PlotOptions plot_options;
  plot_options.velocity = options.velocity;
  if (!options.script_path.empty()) {
    absl::StatusOr<ClipInput> clip = ReadScriptClip(
        options.script_path, *env.in, options.overrides, options.model);
    if (!clip.ok()) return clip.status();
    const GazeScript& script = std::get<GazeScript>(clip->source);
    plot::PlotCurves curves;
    for (const GazeTarget& t : script.targets) {
      curves.targets.push_back({t.onset_s, t.yaw_deg, t.pitch_deg});
    }
    curves.label = absl::StrCat(std::string(SynthesisModeName(script.mode)),
                                " mode", script.blinks ? ", blinks" : "");
    absl::StatusOr<std::vector<Frame>> frames = FetchFrames(client, *clip);
    if (!frames.ok()) return frames.status();
    curves.frames = *std::move(frames);
    panels.push_back(std::move(curves));
    plot_options.title =
        absl::StrCat("Gaze script: ", script.targets.size(), " targets, ",
                     FormatShortest(script.fps), " fps");
  } else {
    for (const GazeRequest& request : options.requests) {
      absl::StatusOr<plot::PlotCurves> curves =
          ShiftPanel(client, request, options.start_frame);
      if (!curves.ok()) return curves.status();
      panels.push_back(*std::move(curves));
    }
    plot_options.title =
        plot::PlotTitle(options.requests.front(), !options.compare_modes);
  }
  AtomicFile file(options.out);
  absl::StatusOr<std::ostream*> opened = file.Open();
  if (!opened.ok()) return OutError(opened.status());
  if (absl::Status s = plot::RenderPlot(panels, plot_options, *format, *opened);
      !s.ok()) {
    return OutError(s);
  }
  absl::Status committed = file.Commit();
  return committed.ok() ? committed : OutError(committed);
}
#else
absl::Status RunPlot(const PlotCommandOptions&, Client&, const CommandEnv&) {
  return absl::UnimplementedError(
      "plot: this headeye was built without the plot library "
      "(HEADEYE_BUILD_PLOT=OFF)");
}
#endif

}  // namespace headeye::cli
