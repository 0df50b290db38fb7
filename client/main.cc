// Copyright 2026 The headeye Authors.
//
// headeye: synthesize head and eye animation for one gaze shift, in-process
// (--local) or from a headeye-server.

#include <algorithm>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "client/cli.h"

ABSL_FLAG(std::optional<double>, angle, std::nullopt,
          "Target yaw in degrees, [-90, 90]; positive and negative are "
          "mirror images. Required.");
ABSL_FLAG(std::optional<double>, display_time, std::nullopt,
          "How long the target is shown, in seconds, (0, 60]. The model uses "
          "its rows [0.5, 2.0] (clamped); the clip lasts at least this long. "
          "Required.");
ABSL_FLAG(std::optional<double>, fps, std::nullopt,
          "Output frame rate in Hz, (0, 1000]; e.g. 24, 29.97, 30, 60, 120. "
          "Required.");
ABSL_FLAG(std::string, mode, "gaze_locked",
          "gaze_locked (default: the gaze holds the target after the "
          "saccade) or paper (the paper's equations literally).");
ABSL_FLAG(uint32_t, start_frame, 0,
          "First frame to output, 0-based, < the clip's frame count N.");
ABSL_FLAG(std::string, format, "csv",
          "Output format: csv (header index,time_s,head_yaw_deg,eye_yaw_deg,"
          "gaze_yaw_deg,eye_phase,head_phase) or jsonl (one JSON object per "
          "frame). Numbers are in shortest round-trip form.");
ABSL_FLAG(std::string, out, "",
          "Output file; written under a temporary name and renamed when "
          "complete. Empty: standard output.");
ABSL_FLAG(bool, local, false,
          "Evaluate the model in-process instead of calling a server.");

namespace {

constexpr char kUsage[] =
    "headeye COMMAND [flags]\n"
    "\n"
    "Commands:\n"
    "  synth  --local --angle DEG --display-time S --fps HZ [--mode M]\n"
    "         [--format csv|jsonl] [--out FILE]   write the clip's frames\n"
    "  plan   --local --angle DEG --display-time S --fps HZ [--mode M]\n"
    "         print the plan (timeline, parameters, frame count) as JSON\n"
    "\n"
    "Exit status: 0 success, 1 the call or the output failed, 2 bad flags\n"
    "or input (one line on stderr names the flag and its range).";

// absl spells flags with underscores; the CLI documents them with dashes
// (--display-time), so the names (not the values) are rewritten first.
std::vector<std::string> NormalizeFlagNames(int argc, char** argv) {
  std::vector<std::string> args(argv, argv + argc);
  for (size_t i = 1; i < args.size(); ++i) {
    std::string& arg = args[i];
    if (arg == "--") break;
    if (arg.size() < 3 || arg[0] != '-') continue;
    const size_t name_begin = arg[1] == '-' ? 2 : 1;
    const size_t name_end = std::min(arg.find('='), arg.size());
    for (size_t k = name_begin; k < name_end; ++k) {
      if (arg[k] == '-') arg[k] = '_';
    }
  }
  return args;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(kUsage);
  std::vector<std::string> args = NormalizeFlagNames(argc, argv);
  std::vector<char*> arg_pointers;
  for (std::string& arg : args) arg_pointers.push_back(arg.data());
  std::vector<char*> positional = absl::ParseCommandLine(
      static_cast<int>(arg_pointers.size()), arg_pointers.data());
  if (positional.size() != 2) {
    std::cerr << "headeye: expected one command (synth or plan); see "
                 "headeye --help\n";
    return headeye::client::kExitUsage;
  }
  headeye::client::CliOptions options;
  options.command = positional[1];
  options.request.angle_deg = absl::GetFlag(FLAGS_angle);
  options.request.display_time_s =
      absl::GetFlag(FLAGS_display_time);
  options.request.fps = absl::GetFlag(FLAGS_fps);
  options.request.mode = absl::GetFlag(FLAGS_mode);
  options.request.start_frame = absl::GetFlag(FLAGS_start_frame);
  options.local = absl::GetFlag(FLAGS_local);
  options.format = absl::GetFlag(FLAGS_format);
  options.out = absl::GetFlag(FLAGS_out);

  auto make_backend = [](const headeye::client::CliOptions& o)
      -> absl::StatusOr<std::unique_ptr<headeye::client::Backend>> {
    if (o.local) return headeye::client::MakeLocalBackend();
    return absl::UnimplementedError(
        "--local: the remote back end is not built yet; pass --local");
  };
  return headeye::client::RunCli(options, make_backend, std::cout, std::cerr);
}
