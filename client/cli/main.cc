// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye: head and eye animation for a gaze shift or a gaze script, in
// any of the three modes (gaze_locked, paper, natural), in-process
// (--local) or from a headeye-server; plots, plans, the server's health
// and models, and calibration. This file parses the flags into CliOptions
// and calls RunCli; the commands live in the table of commands.h.

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "absl/flags/commandlineflag.h"
#include "absl/flags/flag.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_replace.h"
#include "absl/time/time.h"
#include "client/cli/cli.h"
#include "client/cli/commands.h"
#include "common/flag_help.h"
#include "common/flag_names.h"
#include "grpc/support/log.h"
#include "headeye/client/client.h"
#include "headeye/client/health.h"
#include "headeye/client/remote.h"

ABSL_FLAG(std::optional<std::string>, angle, std::nullopt,
          "Target yaw in degrees, [-90, 90]; positive and negative are "
          "mirror images. Required.");
ABSL_FLAG(std::optional<std::string>, display_time, std::nullopt,
          "How long the target is shown, in seconds, (0, 60]. The model uses "
          "its rows [0.5, 2.0] (clamped); the clip lasts at least this long. "
          "Required.");
ABSL_FLAG(std::optional<std::string>, fps, std::nullopt,
          "Output frame rate in Hz, (0, 1000]; e.g. 24, 29.97, 30, 60, 120. "
          "Required.");
ABSL_FLAG(std::string, mode, "gaze_locked",
          "gaze_locked (default: the gaze holds the target after the "
          "saccade), paper (the paper's equations literally) or natural "
          "(gaze_locked's timing with human kinematics: main-sequence "
          "saccade, minimum-jerk head, smooth eye limit). script: the "
          "script's own mode unless --mode is given.");
ABSL_FLAG(std::optional<std::string>, start_frame, std::nullopt,
          "First frame to output, 0-based, in [0, N) where N is the clip's "
          "frame count (headeye plan prints it); default 0.");
ABSL_FLAG(std::string, format, "csv",
          "Output format: csv (header index,time_s,head_yaw_deg,eye_yaw_deg,"
          "gaze_yaw_deg,eye_phase,head_phase), jsonl (one JSON object per "
          "frame; numbers in shortest round-trip form), arkit-csv (ARKit's 14 "
          "eye blendshape weights and the head's angles per frame), gltf "
          "(glTF 2.0 JSON, buffer embedded), glb (binary glTF; needs --out), "
          "bvh (Biovision hierarchy, centimetres) or vrma (VRM Animation; "
          "needs --out). glTF/BVH: nodes head, leftEye, rightEye, Y up, "
          "facing +Z, yaw about +Y (--rig renames and re-rests them); see "
          "docs/export.md.");
ABSL_FLAG(bool, all_channels, false,
          "synth, script: csv and jsonl carry every frame field (the per-eye "
          "angles, the target's direction and distance, upper_lid_deg), not "
          "only the clip's own channels.");
ABSL_FLAG(std::string, rig, "",
          "synth, script with --format gltf, glb, bvh or vrma: the rig the "
          "file is for: headeye (the default for gltf, glb, bvh), vrm (the "
          "default for vrma), mixamo, metahuman, or a rig file FILE.json "
          "(bone names, rest rotations, parents, neck share; "
          "docs/export.md). Rotations are written as rest * delta.");
ABSL_FLAG(std::optional<std::string>, neck_share, std::nullopt,
          "synth, script with --format gltf, glb, bvh or vrma: the share of "
          "the head's rotation the rig's neck bone takes, [0, 1]; overrides "
          "the rig's own (0 for the built-in rigs). Needs a rig with a neck: "
          "vrm (vrma's default), mixamo, metahuman or a rig file with "
          "joints.neck.");
ABSL_FLAG(std::optional<std::string>, arkit_out_deg, std::nullopt,
          "arkit-csv: the eye yaw away from the nose at which eyeLookOut "
          "reaches 1, degrees, (0, 90]; default 45.");
ABSL_FLAG(std::optional<std::string>, arkit_in_deg, std::nullopt,
          "arkit-csv: the eye yaw toward the nose at which eyeLookIn reaches "
          "1, degrees, (0, 90]; default 45.");
ABSL_FLAG(std::optional<std::string>, arkit_up_deg, std::nullopt,
          "arkit-csv: the eye pitch up at which eyeLookUp reaches 1 (and the "
          "lid lift at which eyeWide does), degrees, (0, 90]; default 30.");
ABSL_FLAG(std::optional<std::string>, arkit_down_deg, std::nullopt,
          "arkit-csv: the eye pitch down at which eyeLookDown reaches 1, "
          "degrees, (0, 90]; default 45.");
ABSL_FLAG(std::string, out, "",
          "Output file; written under a temporary name and renamed when "
          "complete. Empty: standard output. calibrate: the model file to "
          "write; simulate-recordings: the recordings directory.");
ABSL_FLAG(bool, expand, false,
          "behave: write the gaze script the behaviour chose (proto3 JSON of "
          "headeye.v1.GazeScript) instead of its frames.");
ABSL_FLAG(bool, plot, false,
          "behave: draw the frames to --out (FILE.svg or FILE.png) with the "
          "conversation's turns marked and the time on the partner's face "
          "shaded.");
ABSL_FLAG(bool, compare_modes, false,
          "plot: draw gaze_locked, paper and natural side by side, sharing "
          "the axes (--mode is ignored).");
ABSL_FLAG(bool, velocity, false,
          "plot: add a row under each panel with the velocity of head, eye "
          "and gaze in deg/s (central differences of the frames).");
ABSL_FLAG(bool, blinks, false,
          "synth, script: gaze-evoked and spontaneous blinks in the "
          "eyelid_closure channel (synth then writes the script columns); "
          "turns them on for a script whose own \"blinks\" is false.");
ABSL_FLAG(bool, life, false,
          "synth, script: every NATURAL life switch (microsaccades and "
          "drift, lids following the gaze, the blink's eye dip, corrective "
          "saccades, variability), seeded by --seed; synth then writes the "
          "one-target script. Needs --mode natural (or a NATURAL script).");
ABSL_FLAG(std::optional<std::string>, target_position, std::nullopt,
          "synth: the target as a point instead of --angle, X,Y,Z in metres "
          "in the character's body frame (from the head's pivot: +X the "
          "character's left, +Y up, +Z the face's direction at rest), e.g. "
          "0.2,0.1,0.4; synth then writes the one-target script looking at "
          "it, each eye fixating the point (and the script's columns).");
ABSL_FLAG(std::string, script, "",
          "plot: draw the gaze script in this file (proto3 JSON of "
          "headeye.v1.GazeScript, - for standard input) instead of one "
          "shift: its targets as marks and a lid strip.");
ABSL_FLAG(bool, local, false,
          "Evaluate the model in-process instead of calling a server.");
ABSL_FLAG(std::string, target, "127.0.0.1:50051",
          "The headeye-server to call (without --local): host:port, "
          "dns:///name:port, or ipv4:host:port,host:port (round_robin).");
ABSL_FLAG(absl::Duration, deadline, absl::Seconds(30),
          "Deadline of each attempt of a call to the server, e.g. 30s, "
          "500ms; > 0. An attempt waits up to this long for the server to "
          "accept a connection (one that is down or restarting is waited "
          "for), then makes the call within what is left; each attempt of a "
          "resumed stream gets its own.");
ABSL_FLAG(int, max_retries, 5,
          "When an attempt fails with UNAVAILABLE (server restarted, "
          "connection lost, no connection within --deadline), try again, "
          "resuming a stream at the next frame, up to this many times in a "
          "row without progress (a frame received resets the count); >= 0. "
          "A server that never comes up fails after (this + 1) x "
          "--deadline.");
ABSL_FLAG(absl::Duration, initial_backoff, absl::Milliseconds(100),
          "The pause before the first retry, > 0; it doubles each retry up "
          "to 2 s (or up to itself if longer), each pause jittered by +-20 "
          "%, and progress resets it.");
ABSL_FLAG(std::string, tls_ca, "",
          "PEM CA bundle that signed the server's certificate: call the "
          "server over TLS (without it, plaintext).");
ABSL_FLAG(std::string, tls_cert, "",
          "PEM client certificate for a server that requires one (mutual "
          "TLS); with --tls-key and --tls-ca.");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls-cert.");

ABSL_FLAG(std::string, model, "",
          "The model: with --local (and for simulate-recordings) the path of "
          "a model file (headeye calibrate writes one; simulate-recordings "
          "also takes 'paper'); without --local the name of a model the "
          "server serves (headeye models lists them). Empty: the built-in "
          "paper tables.");
ABSL_FLAG(std::string, recordings, "",
          "calibrate: the recordings directory (trials.csv, eye.csv, "
          "head.csv; docs/calibration.md).");
ABSL_FLAG(std::string, report, "",
          "calibrate: also write the report (trials.csv, tables.md, "
          "figure6.png, figure6.svg) into this directory.");
ABSL_FLAG(std::string, name, "",
          "calibrate: the model file's name (default: --out's file name "
          "without .json).");
ABSL_FLAG(std::string, description, "",
          "calibrate: the model file's description (free text).");
ABSL_FLAG(bool, noise, false,
          "simulate-recordings: the noisy protocol of docs/calibration.md "
          "(0.1 px eye noise, 0.1 mm marker noise, blink probability 0.2, "
          "parameter variation 0.05); the individual flags override it.");
ABSL_FLAG(bool, progress, false,
          "calibrate, simulate-recordings: draw a progress bar on stderr "
          "even when it is not a terminal (otherwise one line per stage).");
ABSL_FLAG(bool, boundary_before_run, false,
          "calibrate: place each boundary on the sample before the run that "
          "defines it rather than on the run's first sample (the paper's "
          "rule, the default); docs/calibration.md compares the two.");
ABSL_FLAG(std::optional<std::string>, image_width_px, std::nullopt,
          "calibrate, simulate-recordings: equation (1)'s image width w of "
          "the eye tracker's scene camera, pixels, finite, > 0; default 640 "
          "(the paper's).");
ABSL_FLAG(std::optional<std::string>, angle_of_view_deg, std::nullopt,
          "calibrate, simulate-recordings: equation (1)'s horizontal angle of "
          "view phi, degrees, in (0, 180); default 121 (the paper's).");
ABSL_FLAG(std::optional<std::string>, saccade_min_change_deg, std::nullopt,
          "calibrate: t_E2 is the first sample of a run of "
          "--saccade-min-run-samples samples each changing by at least this, "
          "degrees, >= 0; default 0.3 (the paper's).");
ABSL_FLAG(std::optional<std::string>, saccade_min_run_samples, std::nullopt,
          "calibrate: the run length of the t_E2 rule, eye samples, >= 1; "
          "default 3 (the paper's).");
ABSL_FLAG(std::optional<std::string>, vor_min_run_samples, std::nullopt,
          "calibrate: t_E3 is the first sample of a run of this many eye "
          "samples moving against the saccade, >= 1; default 5 (the paper's).");
ABSL_FLAG(std::optional<std::string>, fixation_max_change_deg, std::nullopt,
          "calibrate: t_E4 is the first sample of a run of "
          "--fixation-min-run-samples samples each changing by at most this, "
          "degrees, >= 0; default 0.1 (the paper's).");
ABSL_FLAG(std::optional<std::string>, fixation_min_run_samples, std::nullopt,
          "calibrate: the run length of the t_E4 rule, eye samples, >= 1; "
          "default 2 (the paper's).");
ABSL_FLAG(std::optional<std::string>, head_min_change_deg, std::nullopt,
          "calibrate: t_H2 is the first sample of a run of "
          "--head-min-run-samples samples each changing by at least this, "
          "degrees, >= 0; default 0.1 (the paper's).");
ABSL_FLAG(std::optional<std::string>, head_min_run_samples, std::nullopt,
          "calibrate: the run length of the t_H2 rule, head samples, >= 1; "
          "default 27 (the paper's).");
ABSL_FLAG(std::optional<std::string>, head_reverse_min_run_samples,
          std::nullopt,
          "calibrate: t_H3 is the first sample of a run of this many head "
          "samples moving against the head movement, >= 1; default 1 (the "
          "paper's).");
ABSL_FLAG(std::optional<std::string>, fit_max_iterations, std::nullopt,
          "calibrate: Levenberg-Marquardt iterations per fit of equation (4), "
          ">= 1; default 200.");
ABSL_FLAG(std::optional<std::string>, table_fps, std::nullopt,
          "calibrate: the frame rate the model's durations are written in, "
          "Hz, > 0; default 30 (the paper's).");
ABSL_FLAG(std::optional<std::string>, oculomotor_range_deg, std::nullopt,
          "calibrate: the oculomotor range written into the model (recordings "
          "do not measure it), degrees, > 0; default 50.");
ABSL_FLAG(std::optional<std::string>, method, std::nullopt,
          "calibrate: trajectory (the default: the model's curves fitted to "
          "every sample) or paper (the paper's segmentation rules).");
ABSL_FLAG(std::optional<std::string>, bootstrap_replicates, std::nullopt,
          "calibrate: replicates of the report's parametric bootstrap, "
          "[0, 1000], 0 for none; default 10.");
ABSL_FLAG(std::optional<std::string>, bootstrap_seed, std::nullopt,
          "calibrate: seed of the bootstrap's simulations; default 1.");
ABSL_FLAG(std::optional<std::string>, seed, std::nullopt,
          "A random seed, a whole number in [0, 2^64 - 1]. synth, script: "
          "the blinks' seed (the same script and seed give the same frames "
          "on any replica; overrides a script's own \"seed\"; default 0). "
          "simulate-recordings: the same seed gives the same files; default "
          "1.");
ABSL_FLAG(std::optional<std::string>, subjects, std::nullopt,
          "simulate-recordings: subjects, >= 1; default 9 (the paper's).");
ABSL_FLAG(std::optional<std::string>, sets, std::nullopt,
          "simulate-recordings: sets per subject (each every display time x "
          "every angle), >= 1; default 10 (the paper's).");
ABSL_FLAG(std::optional<std::string>, angles, std::nullopt,
          "simulate-recordings: target angles, degrees, comma-separated, "
          "distinct, in [-90, 90]; default -90,-80,...,90.");
ABSL_FLAG(std::optional<std::string>, display_times, std::nullopt,
          "simulate-recordings: display times, seconds, comma-separated, "
          "distinct, in (0, 60]; default the model's rows.");
ABSL_FLAG(std::optional<std::string>, eye_rate_hz, std::nullopt,
          "simulate-recordings: eye tracker sample rate, Hz, > 0; default 60 "
          "(the paper's).");
ABSL_FLAG(std::optional<std::string>, head_rate_hz, std::nullopt,
          "simulate-recordings: motion capture sample rate, Hz, > 0; default "
          "120 (the paper's).");
ABSL_FLAG(std::optional<std::string>, lead_in_s, std::nullopt,
          "simulate-recordings: samples start this long before the onset "
          "(plus a random phase), seconds, >= 0; default 0.25.");
ABSL_FLAG(std::optional<std::string>, tail_s, std::nullopt,
          "simulate-recordings: samples go on this long after the clip's end, "
          "seconds, >= 0; default 0.3.");
ABSL_FLAG(std::optional<std::string>, eye_noise_px, std::nullopt,
          "simulate-recordings: Gaussian noise on x_px, pixels (SD), >= 0; "
          "default 0 (0.1 with --noise).");
ABSL_FLAG(std::optional<std::string>, marker_noise_m, std::nullopt,
          "simulate-recordings: Gaussian noise on every marker coordinate, "
          "metres (SD), >= 0; default 0 (0.0001 with --noise).");
ABSL_FLAG(std::optional<std::string>, blink_probability, std::nullopt,
          "simulate-recordings: probability of one blink per trial, [0, 1]; "
          "default 0 (0.2 with --noise).");
ABSL_FLAG(std::optional<std::string>, blink_min_s, std::nullopt,
          "simulate-recordings: shortest blink, seconds, >= 0; default 0.1.");
ABSL_FLAG(std::optional<std::string>, blink_max_s, std::nullopt,
          "simulate-recordings: longest blink, seconds, >= --blink-min-s; "
          "default 0.2.");
ABSL_FLAG(std::optional<std::string>, parameter_variation, std::nullopt,
          "simulate-recordings: per-trial relative SD of the eight "
          "parameters, [0, 1]; default 0 (0.05 with --noise).");
ABSL_FLAG(std::optional<std::string>, time_resolution_s, std::nullopt,
          "simulate-recordings: times are rounded to this, seconds, > 0; "
          "default 1e-6.");
ABSL_FLAG(std::optional<std::string>, pixel_resolution_px, std::nullopt,
          "simulate-recordings: x_px is rounded to this, pixels, > 0; default "
          "1e-4.");
ABSL_FLAG(std::optional<std::string>, marker_resolution_m, std::nullopt,
          "simulate-recordings: marker coordinates are rounded to this, "
          "metres, > 0; default 1e-7.");
ABSL_FLAG(std::optional<std::string>, listen, std::nullopt,
          "view: the page's address, host:port; default 127.0.0.1:8080 "
          "(loopback only; port 0 picks a free one).");
ABSL_FLAG(std::optional<std::string>, assets, std::nullopt,
          "view: the directory of the page's files (index.html, viewer.js, "
          "three.js, examples); default share/headeye/view beside the "
          "installed binary.");
ABSL_FLAG(std::optional<std::string>, vmc, std::nullopt,
          "play: where the VMC bundles go, host:port over UDP; default "
          "127.0.0.1:39539.");
ABSL_FLAG(std::optional<std::string>, speed, std::nullopt,
          "play: the playback rate, (0, 100]; default 1 (real time).");

namespace {

// The flags of the analysis and the simulator, passed to the command as
// typed (CliOptions::tuning) when given.
struct TuningFlag {
  const char* name;
  const absl::Flag<std::optional<std::string>>* flag;
};
const TuningFlag kTuningFlags[] = {
    {"image_width_px", &FLAGS_image_width_px},
    {"angle_of_view_deg", &FLAGS_angle_of_view_deg},
    {"saccade_min_change_deg", &FLAGS_saccade_min_change_deg},
    {"saccade_min_run_samples", &FLAGS_saccade_min_run_samples},
    {"vor_min_run_samples", &FLAGS_vor_min_run_samples},
    {"fixation_max_change_deg", &FLAGS_fixation_max_change_deg},
    {"fixation_min_run_samples", &FLAGS_fixation_min_run_samples},
    {"head_min_change_deg", &FLAGS_head_min_change_deg},
    {"head_min_run_samples", &FLAGS_head_min_run_samples},
    {"head_reverse_min_run_samples", &FLAGS_head_reverse_min_run_samples},
    {"fit_max_iterations", &FLAGS_fit_max_iterations},
    {"table_fps", &FLAGS_table_fps},
    {"oculomotor_range_deg", &FLAGS_oculomotor_range_deg},
    {"method", &FLAGS_method},
    {"bootstrap_replicates", &FLAGS_bootstrap_replicates},
    {"bootstrap_seed", &FLAGS_bootstrap_seed},
    {"seed", &FLAGS_seed},
    {"subjects", &FLAGS_subjects},
    {"sets", &FLAGS_sets},
    {"angles", &FLAGS_angles},
    {"display_times", &FLAGS_display_times},
    {"eye_rate_hz", &FLAGS_eye_rate_hz},
    {"head_rate_hz", &FLAGS_head_rate_hz},
    {"lead_in_s", &FLAGS_lead_in_s},
    {"tail_s", &FLAGS_tail_s},
    {"eye_noise_px", &FLAGS_eye_noise_px},
    {"marker_noise_m", &FLAGS_marker_noise_m},
    {"blink_probability", &FLAGS_blink_probability},
    {"blink_min_s", &FLAGS_blink_min_s},
    {"blink_max_s", &FLAGS_blink_max_s},
    {"parameter_variation", &FLAGS_parameter_variation},
    {"time_resolution_s", &FLAGS_time_resolution_s},
    {"pixel_resolution_px", &FLAGS_pixel_resolution_px},
    {"marker_resolution_m", &FLAGS_marker_resolution_m},
    {"listen", &FLAGS_listen},
    {"assets", &FLAGS_assets},
    {"vmc", &FLAGS_vmc},
    {"speed", &FLAGS_speed},
};

// The usage text: the synopsis, the commands from the table, then what
// every command shares.
std::string Usage() {
  return absl::StrCat(
      "headeye COMMAND [flags]\n\n", headeye::cli::CommandsHelp(),
      "\n"
      "--mode is gaze_locked (default), paper or natural; a script keeps its\n"
      "own mode unless --mode is given.\n"
      "--model selects the model: a model file with --local, a name the\n"
      "server serves otherwise (docs/calibration.md); a clip is validated\n"
      "against that model.\n"
      "\n"
      "Without --local, commands call the headeye-server at --target "
      "(default\n"
      "127.0.0.1:50051); --tls-ca for a TLS server. Each attempt waits for "
      "the\n"
      "server to be reachable and has its own --deadline (30s); a stream cut\n"
      "by it, or one that fails with UNAVAILABLE, resumes at the next frame\n"
      "(--max-retries, 5; --initial-backoff, 100ms). health does not wait.\n"
      "\n"
      "Exit status: 0 success, 1 the call or the output failed, 2 bad flags\n"
      "or input (one line on stderr names the flag and its range).");
}

// gRPC's own log lines (handshake failures, connection errors) would
// repeat, in its format, what the one error line says. They are dropped
// unless GRPC_VERBOSITY or GRPC_TRACE asks for them (debugging).
void DropGrpcLog(gpr_log_func_args*) {}

struct ParsedArgs {
  std::vector<std::string> positional;
  std::set<std::string> given;  // Flag names (underscores) on the line.
};

// Parses argv into the absl flags; an unknown flag, a value that does not
// parse or a missing value is one stderr line and nullopt (exit 2). Flags
// are --name=value, --name value (not for bools), --name and --noname for
// bools; "--" ends them.
std::optional<ParsedArgs> ParseFlags(const std::vector<std::string>& args) {
  ParsedArgs parsed;
  std::vector<std::string>& positional = parsed.positional;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") {
      positional.insert(positional.end(), args.begin() + i + 1, args.end());
      break;
    }
    if (arg.size() < 2 || arg[0] != '-') {
      positional.push_back(arg);
      continue;
    }
    const size_t dashes = arg[1] == '-' ? 2 : 1;
    const size_t equals = arg.find('=');
    std::string name =
        arg.substr(dashes, equals == std::string::npos ? std::string::npos
                                                       : equals - dashes);
    const std::string shown = absl::StrReplaceAll(name, {{"_", "-"}});
    absl::CommandLineFlag* flag = absl::FindCommandLineFlag(name);
    std::optional<std::string> value;
    if (equals != std::string::npos) value = arg.substr(equals + 1);
    if (flag == nullptr && absl::StartsWith(name, "no") && !value) {
      flag = absl::FindCommandLineFlag(name.substr(2));
      if (flag != nullptr && flag->IsOfType<bool>()) {
        value = "false";
      } else {
        flag = nullptr;
      }
    }
    if (flag == nullptr || flag->IsRetired()) {
      std::cerr << "headeye: --" << shown
                << ": unknown flag; see headeye --help\n";
      return std::nullopt;
    }
    if (!value.has_value()) {
      if (flag->IsOfType<bool>()) {
        value = "true";
      } else if (i + 1 < args.size()) {
        value = args[++i];
      } else {
        std::cerr << "headeye: --" << shown << ": needs a value\n";
        return std::nullopt;
      }
    }
    std::string error;
    if (!flag->ParseFrom(*value, &error)) {
      std::cerr << "headeye: --" << shown << ": " << error << "\n";
      return std::nullopt;
    }
    parsed.given.insert(std::string(flag->Name()));
  }
  return parsed;
}

}  // namespace

int main(int argc, char** argv) {
  if (std::getenv("GRPC_VERBOSITY") == nullptr &&
      std::getenv("GRPC_TRACE") == nullptr) {
    gpr_set_log_function(&DropGrpcLog);
  }
  const std::string usage = Usage();
  absl::SetProgramUsageMessage(usage);
  // The CLI documents its flags with dashes (--display-time); absl spells
  // them with underscores.
  if (headeye::WantsHelp(argc, argv)) {
    headeye::PrintHelp(usage.c_str(), "client/cli/main.cc", std::cout);
    return headeye::cli::kExitOk;
  }
  const std::vector<std::string> args = headeye::NormalizeFlagNames(argc, argv);
  const std::optional<ParsedArgs> parsed = ParseFlags(args);
  if (!parsed.has_value()) return headeye::cli::kExitUsage;
  const std::vector<std::string>* positional = &parsed->positional;
  const headeye::cli::Command* command =
      positional->empty() ? nullptr
                          : headeye::cli::FindCommand(positional->front());
  if (command == nullptr) {
    std::cerr << "headeye: "
              << (positional->empty() ? std::string("expected a command")
                                      : absl::StrCat("unknown command '",
                                                     positional->front(), "'"))
              << " (" << headeye::cli::CommandNames()
              << "); see headeye --help\n";
    return headeye::cli::kExitUsage;
  }
  if (positional->size() != static_cast<size_t>(command->positional) + 1) {
    std::cerr << "headeye: " << command->name << " "
              << (command->positional == 0
                      ? "takes no arguments besides its flags"
                      : "takes one file (FILE.json, or - for standard input)")
              << "; see headeye --help\n";
    return headeye::cli::kExitUsage;
  }
  headeye::cli::CliOptions options;
  options.command = command->name;
  options.script_path =
      command->positional == 1 ? (*positional)[1] : absl::GetFlag(FLAGS_script);
  if (absl::GetFlag(FLAGS_blinks)) options.blinks = true;
  options.life = absl::GetFlag(FLAGS_life);
  options.target_position = absl::GetFlag(FLAGS_target_position);
  if (const std::optional<std::string> seed = absl::GetFlag(FLAGS_seed)) {
    uint64_t value = 0;
    if (!absl::SimpleAtoi(*seed, &value)) {
      return headeye::cli::ReportError(
          absl::InvalidArgumentError(absl::StrCat(
              "--seed: must be a whole number in [0, 18446744073709551615]; "
              "got '",
              *seed, "'")),
          std::cerr);
    }
    options.seed = value;
  }
  // Whether --mode was typed (a script keeps its own mode otherwise).
  options.mode_given = parsed->given.count("mode") > 0;
  options.start_frame_given = absl::GetFlag(FLAGS_start_frame).has_value();
  headeye::cli::RequestFlagText request_text;
  request_text.angle = absl::GetFlag(FLAGS_angle);
  request_text.display_time = absl::GetFlag(FLAGS_display_time);
  request_text.fps = absl::GetFlag(FLAGS_fps);
  request_text.start_frame = absl::GetFlag(FLAGS_start_frame);
  request_text.mode = absl::GetFlag(FLAGS_mode);
  absl::StatusOr<headeye::cli::RequestFlags> request =
      headeye::cli::ParseRequestFlags(request_text);
  if (!request.ok()) {
    return headeye::cli::ReportError(request.status(), std::cerr);
  }
  options.request = *std::move(request);
  options.local = absl::GetFlag(FLAGS_local);
  options.remote.target = absl::GetFlag(FLAGS_target);
  options.remote.deadline = absl::GetFlag(FLAGS_deadline);
  options.remote.max_retries = absl::GetFlag(FLAGS_max_retries);
  options.remote.initial_backoff = absl::GetFlag(FLAGS_initial_backoff);
  options.remote.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  options.remote.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  options.remote.tls_key = absl::GetFlag(FLAGS_tls_key);
  options.format = absl::GetFlag(FLAGS_format);
  options.out = absl::GetFlag(FLAGS_out);
  options.all_channels = absl::GetFlag(FLAGS_all_channels);
  options.rig = absl::GetFlag(FLAGS_rig);
  options.neck_share = absl::GetFlag(FLAGS_neck_share);
  options.arkit_out_deg = absl::GetFlag(FLAGS_arkit_out_deg);
  options.arkit_in_deg = absl::GetFlag(FLAGS_arkit_in_deg);
  options.arkit_up_deg = absl::GetFlag(FLAGS_arkit_up_deg);
  options.arkit_down_deg = absl::GetFlag(FLAGS_arkit_down_deg);
  options.compare_modes = absl::GetFlag(FLAGS_compare_modes);
  options.expand = absl::GetFlag(FLAGS_expand);
  options.plot = absl::GetFlag(FLAGS_plot);
  options.velocity = absl::GetFlag(FLAGS_velocity);
  options.model = absl::GetFlag(FLAGS_model);
  options.recordings = absl::GetFlag(FLAGS_recordings);
  options.report = absl::GetFlag(FLAGS_report);
  options.name = absl::GetFlag(FLAGS_name);
  options.description = absl::GetFlag(FLAGS_description);
  options.noise = absl::GetFlag(FLAGS_noise);
  options.progress_bar =
      absl::GetFlag(FLAGS_progress) || isatty(STDERR_FILENO) == 1;
  for (const TuningFlag& tuning : kTuningFlags) {
    const std::optional<std::string> value = absl::GetFlag(*tuning.flag);
    if (!value.has_value()) continue;
    options.tuning[absl::StrReplaceAll(tuning.name, {{"_", "-"}})] = *value;
  }
  // false is the analysis's default; only true is passed on (and refused
  // by simulate-recordings, whose option it is not).
  if (absl::GetFlag(FLAGS_boundary_before_run)) {
    options.tuning["boundary-before-run"] = "true";
  }

  auto make_client = [](const headeye::cli::CliOptions& o,
                        const headeye::cli::ModelChoice& model) {
    return headeye::cli::MakeClient(o, model);
  };
  auto check_health = [](const headeye::client::RemoteOptions& remote) {
    return headeye::client::CheckHealth(remote);
  };
  return headeye::cli::RunCli(options, make_client, std::cout, std::cerr,
                              check_health);
}
