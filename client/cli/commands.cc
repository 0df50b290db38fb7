// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "client/cli/commands/behave_command.h"
#include "client/cli/commands/health_command.h"
#include "client/cli/commands/live_command.h"
#include "client/cli/commands/models_command.h"
#include "client/cli/commands/plan_command.h"
#include "client/cli/commands/play_command.h"
#include "client/cli/commands/plot_command.h"
#include "client/cli/commands/script_command.h"
#include "client/cli/commands/synth_command.h"
#include "client/cli/commands/view_command.h"
#ifdef HEADEYE_HAVE_CALIBRATION
#include "client/cli/calibration_commands.h"
#endif

namespace headeye::cli {
namespace {

#ifdef HEADEYE_HAVE_CALIBRATION
int CalibrateCommand(const CliOptions& options, const CommandEnv& env) {
  return RunCalibrate(options, *env.out, *env.err);
}
int SimulateCommand(const CliOptions& options, const CommandEnv& env) {
  return RunSimulateRecordings(options, *env.out, *env.err);
}
#else
int CalibrateCommand(const CliOptions&, const CommandEnv& env) {
  return ReportError(
      absl::UnimplementedError(
          "calibrate: this headeye was built without the calibration "
          "library (HEADEYE_BUILD_CALIBRATION=OFF)"),
      *env.err);
}
int SimulateCommand(const CliOptions&, const CommandEnv& env) {
  return ReportError(
      absl::UnimplementedError(
          "simulate-recordings: this headeye was built without the "
          "calibration library (HEADEYE_BUILD_CALIBRATION=OFF)"),
      *env.err);
}
#endif

// `flags` and those of every command that runs the model locally or on a
// server.
std::vector<const char*> WithBackEnd(std::vector<const char*> flags) {
  flags.insert(flags.end(),
               {"--local", "--model", "--target", "--deadline", "--max-retries",
                "--initial-backoff", "--tls-ca", "--tls-cert", "--tls-key"});
  return flags;
}

// `flags` and those of every command that writes frames (FrameOutputFrom).
std::vector<const char*> WithOutput(std::vector<const char*> flags) {
  flags.insert(flags.end(),
               {"--format", "--out", "--all-channels", "--rig", "--neck-share",
                "--arkit-out-deg", "--arkit-in-deg", "--arkit-up-deg",
                "--arkit-down-deg"});
  return flags;
}

}  // namespace

const std::vector<Command>& Commands() {
  static const auto* const kCommands = new std::vector<Command>{
      {"synth",
       "(--angle DEG | --target-position X,Y,Z) --display-time S --fps HZ\n"
       "[--mode M] [--blinks] [--life] [--seed N] [--start-frame K]\n"
       "[--format F] [--out FILE] [--all-channels] [--rig R]\n"
       "[--neck-share S] [--arkit-*-deg D]",
       "write one gaze shift's frames (glb and vrma need --out); --blinks and\n"
       "--life make it the one-target script with blinks or NATURAL's life,\n"
       "--target-position the one-target script looking at a point (metres,\n"
       "body frame), each eye fixating it (and the script's columns)",
       WithBackEnd(WithOutput({"--angle", "--target-position", "--display-time",
                               "--fps", "--mode", "--start-frame", "--blinks",
                               "--life", "--seed"})),
       [](const CliOptions& o, const CommandEnv& e) {
         return RunClientCommand(o, e, &SynthOptionsFrom, &RunSynth);
       }},
      {"script",
       "FILE.json|- [--mode M] [--blinks] [--life] [--seed N]\n"
       "[--start-frame K] [--format F] [--out FILE] [--all-channels]\n"
       "[--rig R] [--neck-share S] [--arkit-*-deg D]",
       "write a gaze script's frames: proto3 JSON of headeye.v1.GazeScript\n"
       "(targets with onset_s, yaw_deg, pitch_deg, display_time_s; start\n"
       "pose; fps; mode; end_time_s; blinks; seed), read strictly (no\n"
       "trailing commas, single quotes or fields given twice); see\n"
       "examples/scripts/",
       WithBackEnd(WithOutput(
           {"--mode", "--start-frame", "--blinks", "--life", "--seed"})),
       [](const CliOptions& o, const CommandEnv& e) {
         return RunClientCommand(o, e, &ScriptOptionsFrom, &RunScript);
       },
       1},
      {"behave",
       "FILE.json|- [--expand | --plot] [--mode M] [--blinks] [--seed N]\n"
       "[--start-frame K] [--format F] [--out FILE]",
       "choose where a character looks: proto3 JSON of\n"
       "headeye.v1.BehaviourRequest (a script without targets, spans of\n"
       "conversation or idle looking), read strictly; writes the frames,\n"
       "the chosen script (--expand) or a plot with the turns and the time\n"
       "on the partner's face (--plot, --out FILE.svg|png); see\n"
       "examples/behaviours/",
       WithBackEnd({"--expand", "--plot", "--mode", "--start-frame", "--blinks",
                    "--seed", "--format", "--out"}),
       [](const CliOptions& o, const CommandEnv& e) {
         return RunClientCommand(o, e, &BehaveOptionsFrom, &RunBehave);
       },
       1},
      {"live", "FILE.jsonl|- [--format csv|jsonl] [--out DIR]",
       "drive a live session (docs/live.md): one headeye.v1.LiveInput in\n"
       "proto3 JSON a line (add, events, remove, advance_to_s), read\n"
       "strictly; frames as they become due, as CSV with an id column (or\n"
       "--out DIR: one CSV file a character) or JSONL with the id",
       WithBackEnd({"--format", "--out"}), &LiveCommand, 1},
      {"plan", "--angle DEG --display-time S --fps HZ [--mode M]",
       "print a shift's plan (timeline, parameters, frame count) as JSON",
       WithBackEnd({"--angle", "--display-time", "--fps", "--mode"}),
       [](const CliOptions& o, const CommandEnv& e) {
         return RunClientCommand(o, e, &PlanOptionsFrom, &RunPlan);
       }},
      {"plot",
       "(--angle DEG --display-time S --fps HZ [--mode M] [--compare-modes]\n"
       "| --script FILE.json [--blinks] [--life] [--seed N]) [--velocity]\n"
       "--out FILE.svg|FILE.png",
       "draw head, eye and gaze against time with the phases: one shift,\n"
       "the three modes side by side, or a script with its targets and lids",
       WithBackEnd({"--angle", "--display-time", "--fps", "--mode",
                    "--start-frame", "--compare-modes", "--script", "--blinks",
                    "--life", "--seed", "--velocity", "--out"}),
       [](const CliOptions& o, const CommandEnv& e) {
         return RunClientCommand(o, e, &PlotOptionsFrom, &RunPlot);
       }},
      {"view", "[--listen HOST:PORT] [--assets DIR]",
       "serve a page that plays scripts in a browser: a 3-D head and eyes,\n"
       "the curves, a script editor with the examples (docs/viewer.md)",
       WithBackEnd({"--listen", "--assets"}), &ViewCommand},
      {"play",
       "FILE.json|- --vmc HOST:PORT [--speed X] [--mode M] [--blinks]\n"
       "[--seed N] [--start-frame K]",
       "play a gaze script in real time as VMC protocol OSC bundles over\n"
       "UDP: Neck, Head, LeftEye, RightEye, Blink_L, Blink_R",
       WithBackEnd({"--vmc", "--speed", "--mode", "--start-frame", "--blinks",
                    "--seed"}),
       [](const CliOptions& o, const CommandEnv& e) {
         return RunClientCommand(o, e, &PlayOptionsFrom, &RunPlay);
       },
       1},
      {"health",
       "[--target HOST:PORT]",
       "print the server's grpc.health.v1 status; exit 0 only when SERVING",
       {"--target", "--deadline", "--tls-ca", "--tls-cert", "--tls-key"},
       &HealthCommand},
      {"models",
       "[--target HOST:PORT]",
       "list the server's models: name, SHA-256 of the model file\n"
       "('built-in' for paper), description",
       {"--target", "--deadline", "--max-retries", "--initial-backoff",
        "--tls-ca", "--tls-cert", "--tls-key"},
       &ModelsCommand},
      {"calibrate",
       "--recordings DIR --out MODEL.json [--report DIR] [--name N]\n"
       "[--description D] [analysis options]",
       "fit a model file to recordings (docs/calibration.md)",
       {"--recordings",
        "--out",
        "--report",
        "--name",
        "--description",
        "--progress",
        "--boundary-before-run",
        "--image-width-px",
        "--angle-of-view-deg",
        "--saccade-min-change-deg",
        "--saccade-min-run-samples",
        "--vor-min-run-samples",
        "--fixation-max-change-deg",
        "--fixation-min-run-samples",
        "--head-min-change-deg",
        "--head-min-run-samples",
        "--head-reverse-min-run-samples",
        "--fit-max-iterations",
        "--table-fps",
        "--oculomotor-range-deg"},
       &CalibrateCommand},
      {"simulate-recordings",
       "--model paper|FILE --out DIR [--seed N] [--subjects N]\n"
       "[--sets N] [--noise] [simulator options]",
       "write recordings simulated from a model",
       {"--model",
        "--out",
        "--seed",
        "--noise",
        "--progress",
        "--image-width-px",
        "--angle-of-view-deg",
        "--subjects",
        "--sets",
        "--angles",
        "--display-times",
        "--eye-rate-hz",
        "--head-rate-hz",
        "--lead-in-s",
        "--tail-s",
        "--eye-noise-px",
        "--marker-noise-m",
        "--blink-probability",
        "--blink-min-s",
        "--blink-max-s",
        "--parameter-variation",
        "--time-resolution-s",
        "--pixel-resolution-px",
        "--marker-resolution-m"},
       &SimulateCommand},
  };
  return *kCommands;
}

const Command* FindCommand(std::string_view name) {
  for (const Command& command : Commands()) {
    if (name == command.name) return &command;
  }
  return nullptr;
}

std::string CommandNames() {
  std::vector<std::string> names;
  for (const Command& command : Commands()) names.push_back(command.name);
  const std::string last = names.back();
  names.pop_back();
  return absl::StrCat(absl::StrJoin(names, ", "), " or ", last);
}

std::string CommandsHelp() {
  std::string help = "Commands:\n";
  auto indented = [](const char* text, const char* first, const char* rest) {
    std::string out = first;
    for (const char* c = text; *c != '\0'; ++c) {
      out.push_back(*c);
      if (*c == '\n') out.append(rest);
    }
    return out + "\n";
  };
  for (const Command& command : Commands()) {
    absl::StrAppend(&help, "  ", command.name, " ",
                    indented(command.synopsis, "", "      "),
                    indented(command.help, "      ", "      "));
    // Its flags, wrapped at 76 columns.
    std::string line = "      flags:";
    for (const char* flag : command.flags) {
      if (line.size() + 1 + std::string_view(flag).size() > 76) {
        absl::StrAppend(&help, line, "\n");
        line = "            ";
      }
      absl::StrAppend(&line, " ", flag);
    }
    absl::StrAppend(&help, line, "\n");
  }
  return help;
}

}  // namespace headeye::cli
