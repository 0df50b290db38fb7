// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The `headeye` command, minus flag parsing: main() turns flags into
// CliOptions and calls RunCli, which tests call directly. RunCli looks the
// command up in the one command table (commands.h), whose entry turns the
// flags into that command's own options and runs it.

#ifndef HEADEYE_CLIENT_CLI_CLI_H_
#define HEADEYE_CLIENT_CLI_CLI_H_

#include <cstdint>
#include <functional>
#include <istream>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>

#include "absl/status/statusor.h"
#include "headeye/client/client.h"
#include "headeye/client/remote.h"
#include "headeye/model/plan.h"
#include "headeye/model/request.h"
#include "headeye/model/tables.h"

namespace headeye::cli {

using client::Client;
using client::RemoteOptions;

// Exit codes of RunCli.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // The call or the output failed.
inline constexpr int kExitUsage = 2;    // Bad flags or input; nothing ran.

// The request as the user typed it; unset numbers are reported as missing.
struct RequestFlags {
  std::optional<double> angle_deg;       // --angle, degrees, [-90, 90].
  std::optional<double> display_time_s;  // --display-time, seconds, (0, 60].
  std::optional<double> fps;             // --fps, Hz, (0, 1000].
  std::string mode = "gaze_locked";      // --mode: gaze_locked, paper, natural.
  uint32_t start_frame = 0;              // --start-frame, < N.
};

// The request flags as typed. The CLI parses the numbers itself, so that a
// typo ("--angle=abc") gets the same one-line error, naming the flag and its
// range, with exit code kExitUsage, as an out-of-range value.
struct RequestFlagText {
  std::optional<std::string> angle;         // --angle
  std::optional<std::string> display_time;  // --display-time
  std::optional<std::string> fps;           // --fps
  std::optional<std::string> start_frame;   // --start-frame
  std::string mode = "gaze_locked";         // --mode
};

// Parses `text` into RequestFlags (ranges are checked by BuildRequest).
// INVALID_ARGUMENT "--angle: must be a number ... (degrees, [-90, 90]);
// got 'abc'" for text that is not a number (or, for --start-frame, not a
// whole number in [0, 4294967295]).
absl::StatusOr<RequestFlags> ParseRequestFlags(const RequestFlagText& text);

// Writes `status` as one stderr line the way RunCli does and returns its
// exit code (kExitUsage for bad input, kExitFailure otherwise).
int ReportError(const absl::Status& status, std::ostream& err);

// A connection failure reworded for the user: when `status` is UNAVAILABLE
// and its message shows a TLS mismatch (a plaintext client whose
// connection the server closed during the handshake, or a TLS handshake
// against a plaintext server), the message gains a hint at the flag to
// pass or drop ("the server may require TLS: pass --tls-ca ..."). Other
// statuses come back as they are.
absl::Status WithTlsHint(const absl::Status& status, bool tls);

struct CliOptions {
  // "synth", "script", "behave", "plan", "plot", "health", "models",
  // "calibrate" or "simulate-recordings".
  std::string command;
  RequestFlags request;
  bool local = false;  // --local: the model in-process, no server.
  RemoteOptions remote;
  std::string format = "csv";  // --format, see FrameFormats().
  std::string out;             // --out; empty = standard output.
  // The writers' options as typed (FrameOutputFrom checks them): --rig
  // (a built-in name or a rig file, for gltf, glb, bvh, vrma),
  // --neck-share, the four --arkit-*-deg ranges (arkit-csv), and
  // --all-channels (every Frame field in csv and jsonl).
  std::string rig;
  std::optional<std::string> neck_share;
  std::optional<std::string> arkit_out_deg;
  std::optional<std::string> arkit_in_deg;
  std::optional<std::string> arkit_up_deg;
  std::optional<std::string> arkit_down_deg;
  bool all_channels = false;
  // plot --compare-modes: draw GAZE_LOCKED, PAPER and NATURAL side by side
  // (--mode is then ignored).
  bool compare_modes = false;
  // plot --velocity: a velocity row (deg/s) under each panel's positions.
  bool velocity = false;
  // `script FILE` / `plot --script FILE`: the gaze script's path, "-" for
  // standard input; empty for the single-shift commands.
  std::string script_path;
  // behave --expand: write the expanded script instead of frames; behave
  // --plot: draw the frames with the behaviour's marks to --out.
  bool expand = false;
  bool plot = false;
  // --blinks / --seed when given (they override the script's own blinks
  // and seed; on synth, --blinks turns the shift into a one-target script
  // with blinks).
  std::optional<bool> blinks;
  std::optional<uint64_t> seed;
  // --life: every life switch on (a script's own switches are kept
  // otherwise; on synth, the shift becomes the one-target script, which
  // alone carries life on the wire).
  bool life = false;
  // synth --target-position "X,Y,Z" as typed (SynthOptionsFrom parses it):
  // the target as a point, metres in the body frame, instead of --angle.
  std::optional<std::string> target_position;
  // Whether --mode and --start-frame were given (a script has its own).
  bool mode_given = false;
  bool start_frame_given = false;
  // --model. Local mode (and simulate-recordings): the path of a model file
  // (LoadModelFile), "" = the built-in paper tables; simulate-recordings
  // also takes "paper". Remote mode: the name of a model the server serves
  // (RemoteOptions::model), "" = "paper".
  std::string model;

  // calibrate: --recordings DIR (trials.csv, eye.csv, head.csv), --out
  // MODEL.json (above), --report DIR (trials.csv, tables.md, figure 6),
  // --name (default: --out's file name without .json) and --description
  // of the model file.
  std::string recordings;
  std::string report;
  std::string name;
  std::string description;
  // simulate-recordings --noise: the noisy preset of docs/calibration.md
  // (0.1 px eye noise, 0.1 mm marker noise, blink probability 0.2,
  // parameter variation 0.05) before the individual flags apply.
  bool noise = false;
  // The options of the analysis and of the simulator as typed, by flag
  // name with dashes ("saccade-min-change-deg" -> "0.5"), only those given;
  // the command parses them (naming the flag when one is not a number or
  // out of range) and refuses those that are not its own.
  std::map<std::string, std::string> tuning;
  // calibrate and simulate-recordings report progress on `err`: a redrawn
  // bar when true (main: stderr is a terminal, or --progress), otherwise
  // one line per stage as it ends.
  bool progress_bar = false;
};

// The model a command runs on, resolved from --model before anything is
// validated against it, so a clip is checked against the tables that will
// evaluate it (a start pose inside a custom model's wider eye range is
// accepted with that model).
struct ModelChoice {
  // The tables: the --model file's with --local, the built-in ones with
  // --local and no --model or for the server's built-in "paper"; unset for
  // a model the server serves by another name, whose tables only the
  // server has (it validates what depends on them).
  std::optional<ModelTables> tables;
  // What GazePlan.model says: the server's model name ("paper" for the
  // built-in), or the --model file's path with --local.
  std::string name;
};

// The model of `options`: with --local, LoadModelFile(options.model)
// (INVALID_ARGUMENT "--model: FILE: FIELD: what" when it cannot be loaded)
// or the built-in tables; without, the name, tables known only for the
// built-in.
absl::StatusOr<ModelChoice> ResolveModel(const CliOptions& options);

// Builds the client a command uses, on the model already resolved. Tests
// can substitute their own.
using ClientFactory = std::function<absl::StatusOr<std::unique_ptr<Client>>(
    const CliOptions& options, const ModelChoice& model)>;

// The back end main() uses: the model in-process with model.tables, or the
// server at options.remote with RemoteOptions::model = options.model.
absl::StatusOr<std::unique_ptr<Client>> MakeClient(const CliOptions& options,
                                                   const ModelChoice& model);

// A validation error from the model or the server, reworded to lead with
// the CLI flag for its field (FlagForField): "--angle: angle_deg must ...".
absl::Status WithFlag(const absl::Status& status);

// An error about the --out file, leading with the flag.
absl::Status OutError(const absl::Status& status);

// The CLI flag that sets a model field ("angle_deg" -> "--angle").
std::string FlagForField(const std::string& field);

// Parses --mode ("gaze_locked", "paper" or "natural", any case).
absl::StatusOr<SynthesisMode> ParseMode(const std::string& text);

// The validated request, or INVALID_ARGUMENT whose message starts with the
// flag at fault ("--angle: angle_deg must be ...").
absl::StatusOr<GazeRequest> BuildRequest(const RequestFlags& flags);

// Answers `headeye health`: the server's grpc.health.v1 status ("SERVING",
// "NOT_SERVING", ...) or the call's error. Tests can substitute their own.
using HealthChecker =
    std::function<absl::StatusOr<std::string>(const RemoteOptions& remote)>;

// What a command runs with besides its options: the back ends and the
// standard streams.
struct CommandEnv {
  ClientFactory make_client;
  HealthChecker check_health;  // May be empty: health then fails.
  std::istream* in = nullptr;  // `script -`.
  std::ostream* out = nullptr;
  std::ostream* err = nullptr;
};

// Runs `options.command` (FindCommand in commands.h), writing results to
// `out` (or options.out) and one line per error to `err`. Returns a kExit*
// code: an unknown command is kExitUsage. `health` prints the status from
// `check_health` and exits kExitOk only for SERVING.
int RunCli(const CliOptions& options, const ClientFactory& make_client,
           std::ostream& out, std::ostream& err,
           const HealthChecker& check_health = nullptr);

// The plan as the proto3 JSON mapping of headeye.v1.GazePlan (the same
// object a gRPC client gets from Plan, field names as in the .proto),
// pretty-printed and newline-terminated. Doubles keep every bit (protobuf
// prints them in shortest round-trip form). `model` goes into
// GazePlan.model: the CLI passes the server's model name, or the --model
// file's path in local mode, "paper" for the built-in tables.
std::string PlanToJson(const GazePlan& plan, const std::string& model = "");

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_CLI_H_
