// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/behave_command.h"

#include <optional>
#include <utility>
#include <variant>
#include <vector>

#include "absl/strings/str_cat.h"
#include "client/cli/clip.h"
#include "common/atomic_file.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/numbers.h"
#include "headeye/v1/headeye.pb.h"
#include "proto/behaviour_wire.h"
#include "proto/strict_json.h"
#include "proto/wire.h"
#ifdef HEADEYE_HAVE_PLOT
#include "headeye/plot/plot.h"
#endif

namespace headeye::cli {
namespace {

absl::Status BehaveError(const absl::Status& status) {
  absl::Status out(status.code(), absl::StrCat("behave: ", status.message()));
  status.ForEachPayload([&out](absl::string_view url, const absl::Cord& p) {
    out.SetPayload(url, p);
  });
  return out;
}

absl::StatusOr<v1::BehaviourRequest> ReadRequest(const std::string& path,
                                                 std::istream& in) {
  absl::StatusOr<std::string> json =
      ReadCommandInput("behave", "request file", path, in);
  if (!json.ok()) return json.status();
  v1::BehaviourRequest proto;
  if (absl::Status s = wire::StrictJsonToMessage(*json, &proto); !s.ok()) {
    return BehaveError(s);
  }
  return proto;
}

// The script the request amounts to, its overrides applied first. A model
// the server serves by name has tables only the server knows: the request
// is expanded and checked with the built-in tables, the server checks the
// start pose again against its own.
absl::StatusOr<GazeScript> ExpandRequest(v1::BehaviourRequest proto,
                                         const BehaveOptions& options) {
  v1::GazeScript* script = proto.mutable_script();
  if (options.overrides.mode) {
    script->set_mode(wire::ModeToProto(*options.overrides.mode));
  }
  if (options.overrides.blinks) script->set_blinks(*options.overrides.blinks);
  if (options.overrides.seed) script->set_seed(*options.overrides.seed);
  const ModelTables& tables = options.model.tables.has_value()
                                  ? *options.model.tables
                                  : DefaultModelTables();
  absl::StatusOr<GazeScript> expanded =
      wire::ExpandBehaviourRequest(proto, tables);
  if (!expanded.ok()) return BehaveError(expanded.status());
  return expanded;
}

absl::Status WriteText(const std::string& text, const std::string& out,
                       std::ostream& stdout_stream) {
  if (out.empty()) {
    stdout_stream << text;
    return absl::OkStatus();
  }
  AtomicFile file(out);
  absl::StatusOr<std::ostream*> opened = file.Open();
  if (!opened.ok()) return OutError(opened.status());
  **opened << text;
  absl::Status committed = file.Commit();
  return committed.ok() ? committed : OutError(committed);
}

#ifdef HEADEYE_HAVE_PLOT
// The turns as marks and the time on the partner's face as shaded spans.
void AddBehaviourMarks(const BehaviourRequest& request,
                       const std::vector<Frame>& frames,
                       plot::ClipDescription* description) {
  const Vec3 eye =
      request.script.rig.eye_midpoint.value_or(kDefaultEyeMidpoint);
  for (const BehaviourSpan& span : request.spans) {
    const auto* talk = std::get_if<Conversation>(&span.kind);
    if (talk == nullptr) {
      description->marks.push_back({span.start_s, "idle"});
      continue;
    }
    for (const Turn& turn : talk->turns) {
      description->marks.push_back(
          {turn.start_s, turn.role == Role::kSpeaking ? "S" : "L"});
    }
    std::optional<double> since;
    double last = span.start_s;
    for (const Frame& f : frames) {
      if (f.time_s < span.start_s || f.time_s >= span.end_s) continue;
      const bool on = GazeAngleToDeg(f, talk->partner_eyes, eye) <= kOnFaceDeg;
      if (on && !since) since = f.time_s;
      if (!on && since) {
        description->shaded.push_back({*since, f.time_s});
        since.reset();
      }
      last = f.time_s;
    }
    if (since && last > *since) description->shaded.push_back({*since, last});
  }
}

absl::Status PlotBehaviour(const BehaveOptions& options, Client& client,
                           const BehaviourRequest& request,
                           const ClipInput& clip) {
  absl::StatusOr<plot::PlotImageFormat> format =
      plot::PlotFormatForPath(options.output.out);
  if (!format.ok()) return OutError(format.status());
  const GazeScript& script = std::get<GazeScript>(clip.source);
  plot::PlotClip panel;
  panel.description = plot::DescribeScript(script);
  // Hundreds of targets, most of them points: the curves, the turns and
  // the face time say what they do better than their levels would.
  panel.description.targets.clear();
  absl::Status streamed = StreamClip(client, clip, [&panel](const Frame& f) {
    panel.frames.push_back(f);
    return absl::OkStatus();
  });
  if (!streamed.ok()) return streamed;
  AddBehaviourMarks(request, panel.frames, &panel.description);
  plot::PlotOptions plot_options;
  plot_options.title = absl::StrCat(
      "Gaze behaviour, ", script.targets.size(),
      " targets: green = gaze on the partner's face, lines = turns (S "
      "speaking, L listening)");
  AtomicFile file(options.output.out);
  absl::StatusOr<std::ostream*> opened = file.Open();
  if (!opened.ok()) return OutError(opened.status());
  if (absl::Status s =
          plot::RenderPlot({panel}, plot_options, *format, *opened);
      !s.ok()) {
    return OutError(s);
  }
  absl::Status committed = file.Commit();
  return committed.ok() ? committed : OutError(committed);
}
#else
absl::Status PlotBehaviour(const BehaveOptions&, Client&,
                           const BehaviourRequest&, const ClipInput&) {
  return absl::UnimplementedError(
      "behave --plot: this headeye was built without the plot library "
      "(HEADEYE_BUILD_PLOT=OFF)");
}
#endif

}  // namespace

absl::StatusOr<BehaveOptions> BehaveOptionsFrom(const CliOptions& options,
                                                const ModelChoice& model) {
  absl::StatusOr<ScriptOverrides> overrides = ScriptOverridesFrom(options);
  if (!overrides.ok()) return overrides.status();
  BehaveOptions behave;
  behave.path = options.script_path;
  behave.overrides = *overrides;
  behave.model = model;
  behave.output.format = options.format;
  behave.output.out = options.out;
  behave.expand = options.expand;
  behave.plot = options.plot;
  if (behave.expand && behave.plot) {
    return absl::InvalidArgumentError(
        "--expand, --plot: give one (the script, or its plot)");
  }
  if (behave.plot && behave.output.out.empty()) {
    return absl::InvalidArgumentError(
        "--out: required for behave --plot (FILE.svg or FILE.png)");
  }
  return behave;
}

absl::Status RunBehave(const BehaveOptions& options, Client& client,
                       const CommandEnv& env) {
  absl::StatusOr<v1::BehaviourRequest> proto =
      ReadRequest(options.path, *env.in);
  if (!proto.ok()) return proto.status();
  absl::StatusOr<GazeScript> script = ExpandRequest(*proto, options);
  if (!script.ok()) return script.status();
  const uint32_t start_frame =
      options.overrides.start_frame.value_or(proto->script().start_frame());
  if (options.expand) {
    const v1::GazeScript out = wire::ScriptToProto(
        *script, start_frame, proto->script().frames_per_chunk(),
        proto->script().model());
    std::string json;
    google::protobuf::util::JsonPrintOptions print;
    print.add_whitespace = true;
    print.preserve_proto_field_names = true;
    const auto printed =
        google::protobuf::util::MessageToJsonString(out, &json, print);
    if (!printed.ok()) {
      return absl::InternalError(
          absl::StrCat("behave --expand: cannot print the script: ",
                       std::string(printed.message())));
    }
    return WriteText(json, options.output.out, *env.out);
  }
  const ClipInput clip = ScriptClip(*script, start_frame);
  if (options.plot) {
    return PlotBehaviour(options, client, wire::ToModel(*proto), clip);
  }
  return WriteClip(options.output, client, clip, *env.out);
}

}  // namespace headeye::cli
