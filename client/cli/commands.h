// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The one table of the CLI's commands: name, synopsis, help, the flags it
// reads, and its Run function. RunCli dispatches through it and --help is
// written from it, so a command is added in one place (its own file under
// commands/, one options struct, one entry here).

#ifndef HEADEYE_CLIENT_CLI_COMMANDS_H_
#define HEADEYE_CLIENT_CLI_COMMANDS_H_

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "client/cli/cli.h"

namespace headeye::cli {

struct Command {
  const char* name;
  // The arguments after the name, as --help shows them ("FILE.json|-
  // [--local] ...").
  const char* synopsis;
  const char* help;  // One or two lines of what it does.
  // The flags it reads, dashed ("--angle"), as --help lists them.
  std::vector<const char*> flags;
  // Turns `options` into the command's own options and runs it: a kExit*
  // code, errors written to env.err as one line (ReportError).
  int (*run)(const CliOptions& options, const CommandEnv& env);
  // Positional arguments after the name: 0, or 1 for `script FILE`.
  int positional = 0;
};

// Every command, in the order --help lists them.
const std::vector<Command>& Commands();

// The command named `name`, or nullptr.
const Command* FindCommand(std::string_view name);

// "synth, script, plan, ... or simulate-recordings".
std::string CommandNames();

// The "Commands:" section of --help, from the table: each command's
// synopsis, help and flags.
std::string CommandsHelp();

// The run of a command that calls the model: resolves the model
// (ResolveModel), turns `cli` into its options with `from` (validated
// against that model), makes the client and calls `run`; each error is
// one line on env.err (a connection error with WithTlsHint).
template <typename Options>
int RunClientCommand(const CliOptions& cli, const CommandEnv& env,
                     absl::StatusOr<Options> (*from)(const CliOptions&,
                                                     const ModelChoice&),
                     absl::Status (*run)(const Options&, Client&,
                                         const CommandEnv&)) {
  absl::StatusOr<ModelChoice> model = ResolveModel(cli);
  if (!model.ok()) return ReportError(model.status(), *env.err);
  absl::StatusOr<Options> options = from(cli, *model);
  if (!options.ok()) return ReportError(options.status(), *env.err);
  absl::StatusOr<std::unique_ptr<Client>> client = env.make_client(cli, *model);
  if (!client.ok()) return ReportError(WithFlag(client.status()), *env.err);
  const absl::Status status = run(*options, **client, env);
  if (status.ok()) return kExitOk;
  return ReportError(
      cli.local ? status : WithTlsHint(status, !cli.remote.tls_ca.empty()),
      *env.err);
}

}  // namespace headeye::cli

#endif  // HEADEYE_CLIENT_CLI_COMMANDS_H_
