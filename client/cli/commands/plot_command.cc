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

// A clip's panel: its frames and description (a single shift's from its
// plan, whose exact times place the phase bands; a script's from itself).
absl::StatusOr<plot::PlotClip> Panel(Client& client, const ClipInput& clip) {
  plot::PlotClip panel;
  if (const GazeRequest* request = std::get_if<GazeRequest>(&clip.source)) {
    absl::StatusOr<GazePlan> plan = client.Plan(*request);
    if (!plan.ok()) return WithFlag(plan.status());
    panel.description = plot::DescribeShift(*plan);
  } else {
    panel.description = plot::DescribeScript(std::get<GazeScript>(clip.source));
  }
  absl::StatusOr<std::vector<Frame>> frames = FetchFrames(client, clip);
  if (!frames.ok()) return frames.status();
  panel.frames = *std::move(frames);
  return panel;
}

}  // namespace

absl::Status RunPlot(const PlotCommandOptions& options, Client& client,
                     const CommandEnv& env) {
  absl::StatusOr<plot::PlotImageFormat> format =
      plot::PlotFormatForPath(options.out);
  if (!format.ok()) return OutError(format.status());
  std::vector<ClipInput> clips;
  plot::PlotOptions plot_options;
  plot_options.velocity = options.velocity;
  if (!options.script_path.empty()) {
    absl::StatusOr<ClipInput> clip = ReadScriptClip(
        options.script_path, *env.in, options.overrides, options.model);
    if (!clip.ok()) return clip.status();
    const GazeScript& script = std::get<GazeScript>(clip->source);
    plot_options.title =
        absl::StrCat("Gaze script: ", script.targets.size(), " targets, ",
                     FormatShortest(script.fps), " fps");
    clips.push_back(*std::move(clip));
  } else {
    for (const GazeRequest& request : options.requests) {
      clips.push_back(ShiftClip(request, options.start_frame));
    }
    plot_options.title =
        plot::PlotTitle(options.requests.front(), !options.compare_modes);
  }
  std::vector<plot::PlotClip> panels;
  for (const ClipInput& clip : clips) {
    absl::StatusOr<plot::PlotClip> panel = Panel(client, clip);
    if (!panel.ok()) return panel.status();
    panels.push_back(*std::move(panel));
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
