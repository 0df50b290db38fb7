// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// `headeye calibrate` and `headeye simulate-recordings`: the calibration
// library (headeye::calibration) behind CLI flags. Built only with
// HEADEYE_BUILD_CALIBRATION=ON; without it, the command table
// (commands.cc) answers both commands with "not built".

#ifndef HEADEYE_CLIENT_CLI_CALIBRATION_COMMANDS_H_
#define HEADEYE_CLIENT_CLI_CALIBRATION_COMMANDS_H_

#include <ostream>

#include "client/cli/cli.h"

namespace headeye::cli {

// calibrate --recordings DIR --out MODEL.json [--report DIR] [--name N]
// [--description D] [analysis options]: reads the recordings, analyses and
// fits them (CalibrationOptions from options.tuning), writes the model file
// and the report, prints one summary line on `out`. Bad input (a flag, a
// malformed CSV file: the error names file, line and column) is kExitUsage.
int RunCalibrate(const CliOptions& options, std::ostream& out,
                 std::ostream& err);

// simulate-recordings --model paper|FILE --out DIR [--seed N]
// [--subjects N] [--sets N] [--noise] [simulator options]: writes
// trials.csv, eye.csv and head.csv simulated from the model into DIR.
int RunSimulateRecordings(const CliOptions& options, std::ostream& out,
                          std::ostream& err);

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_CALIBRATION_COMMANDS_H_
