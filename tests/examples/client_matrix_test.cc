// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// One matrix of cases (client_matrix.json) run by the three clients a user
// may pick: the headeye CLI, the Python client (examples/python) and the
// Node.js client (examples/node), against the same real servers (plaintext,
// TLS, mutual TLS, each serving the built-in model and a "narrow" one). The
// three CSV outputs of a case must agree cell by cell: text exactly,
// numbers to 1e-9. A case with differs_from_paper must also differ from the
// same case without --model, so a client that ignored --model would fail.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/numbers.h"
#include "absl/strings/str_split.h"
#include "gtest/gtest.h"
#include "headeye/model/numbers.h"
#include "nlohmann/json.hpp"
#include "tests/support/certificates.h"
#include "tests/support/programs.h"
#include "tests/support/temp_dir.h"

namespace headeye::testing {
namespace {

using nlohmann::json;

constexpr double kTolerance = 1e-9;

// A CSV output: its header and its rows, split at commas.
struct Table {
  std::string header;
  std::vector<std::vector<std::string>> rows;
};

Table ParseCsv(const std::string& text) {
  Table table;
  const std::vector<std::string> lines = SplitLines(text);
  if (lines.empty()) return table;
  table.header = lines[0];
  for (size_t i = 1; i < lines.size(); ++i) {
    table.rows.push_back(absl::StrSplit(lines[i], ','));
  }
  return table;
}

// "" when `a` and `b` agree (same header, rows and cells; numbers within
// `tolerance`), else the first difference.
std::string Difference(const Table& a, const Table& b, double tolerance) {
  if (a.header != b.header) {
    return "header '" + a.header + "' vs '" + b.header + "'";
  }
  if (a.rows.size() != b.rows.size()) {
    return std::to_string(a.rows.size()) + " rows vs " +
           std::to_string(b.rows.size());
  }
  for (size_t r = 0; r < a.rows.size(); ++r) {
    if (a.rows[r].size() != b.rows[r].size()) {
      return "row " + std::to_string(r) + ": cell counts differ";
    }
    for (size_t c = 0; c < a.rows[r].size(); ++c) {
      const std::string& x = a.rows[r][c];
      const std::string& y = b.rows[r][c];
      double u = 0, v = 0;
      const bool numbers = absl::SimpleAtod(x, &u) && absl::SimpleAtod(y, &v);
      if (numbers ? !(std::abs(u - v) <= tolerance) : x != y) {
        return "row " + std::to_string(r) + " cell " + std::to_string(c) +
               ": '" + x + "' vs '" + y + "'";
      }
    }
  }
  return "";
}

std::string NodeBinary() {
  const std::string configured = HEADEYE_NODE_PATH;
  if (!configured.empty() && access(configured.c_str(), X_OK) == 0) {
    return configured;
  }
  return "node";  // Looked up on PATH.
}

// The paper's model file with a narrower oculomotor range, so that the
// clips of large targets differ from the built-in model's.
bool WriteNarrowModel(const std::string& path) {
  std::ifstream in(std::string(HEADEYE_SOURCE_DIR) + "/models/paper.json");
  json model = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (model.is_discarded()) return false;
  model["name"] = "narrow";
  model["description"] =
      "The paper's tables with a 35 degree oculomotor range.";
  model["oculomotor_range_deg"] = 35;
  std::ofstream(path) << model.dump(1) << "\n";
  return true;
}

class ClientMatrixTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ifstream in(HEADEYE_CLIENT_MATRIX);
    matrix_ = json::parse(in, nullptr, /*allow_exceptions=*/false);
    ASSERT_FALSE(matrix_.is_discarded()) << HEADEYE_CLIENT_MATRIX;
  }

  // The three servers every case may need: plaintext, TLS and mutual TLS,
  // each serving the built-in model and "narrow".
  void StartServers() {
    certificates_ = std::make_unique<TestCertificates>();
    ASSERT_TRUE(certificates_->ok());
    const std::string model = dir_.File("narrow.json");
    ASSERT_TRUE(WriteNarrowModel(model));
    const std::vector<std::string> serve = {"--model=narrow=" + model,
                                            "--log-level=warn"};
    std::vector<std::string> tls = serve;
    tls.insert(tls.end(), {"--tls-cert=" + Cert("server.pem"),
                           "--tls-key=" + Cert("server.key")});
    std::vector<std::string> mutual = tls;
    mutual.push_back("--tls-client-ca=" + Cert("ca.pem"));
    ASSERT_TRUE(servers_["plaintext"].Start(serve));
    ASSERT_TRUE(servers_["server"].Start(tls));
    ASSERT_TRUE(servers_["mutual"].Start(mutual));
  }

  std::string Cert(const std::string& name) const {
    return certificates_->Path(name);
  }

  // The flags every client takes alike for `c`: target, TLS, model, start.
  std::vector<std::string> CommonFlags(const json& c, bool with_model) const {
    const std::string tls = c.value("tls", "plaintext");
    std::vector<std::string> flags = {"--target", servers_.at(tls).target()};
    if (tls != "plaintext") {
      flags.insert(flags.end(), {"--tls-ca", Cert("ca.pem")});
    }
    if (tls == "mutual") {
      flags.insert(flags.end(), {"--tls-cert", Cert("client.pem"), "--tls-key",
                                 Cert("client.key")});
    }
    if (with_model && c.contains("model")) {
      flags.insert(flags.end(), {"--model", c["model"].get<std::string>()});
    }
    if (c.contains("start_frame")) {
      flags.insert(flags.end(), {"--start-frame",
                                 std::to_string(c["start_frame"].get<int>())});
    }
    return flags;
  }

  // The case's request flags, with `script_flag` before a script's path
  // ("" for the CLI's `script FILE`).
  std::vector<std::string> RequestFlags(const json& c,
                                        const std::string& script_flag) {
    if (c.contains("script")) {
      std::string path;
      if (c["script"].is_string()) {
        path = std::string(HEADEYE_SOURCE_DIR) + "/" +
               c["script"].get<std::string>();
      } else {
        path = dir_.File(c["name"].get<std::string>() + ".json");
        std::ofstream(path) << c["script"].dump() << "\n";
      }
      if (script_flag.empty()) return {path};
      return {script_flag, path};
    }
    const json& s = c["shift"];
    return {"--angle",        FormatShortest(s["angle"].get<double>()),
            "--display-time", FormatShortest(s["display_time"].get<double>()),
            "--fps",          FormatShortest(s["fps"].get<double>()),
            "--mode",         s["mode"].get<std::string>()};
  }

  SubprocessResult RunCli(const json& c, bool with_model = true) {
    std::vector<std::string> args = {c.contains("script") ? "script" : "synth"};
    for (const std::string& f : RequestFlags(c, "")) args.push_back(f);
    for (const std::string& f : CommonFlags(c, with_model)) args.push_back(f);
    return RunHeadeye(args);
  }

  SubprocessResult RunPython(const json& c) {
    std::vector<std::string> argv = {"/usr/bin/python3", HEADEYE_PYTHON_CLIENT};
    for (const std::string& f : RequestFlags(c, "--script")) argv.push_back(f);
    for (const std::string& f : CommonFlags(c, true)) argv.push_back(f);
    SubprocessOptions options;
    options.env["HEADEYE_PYTHON_STUBS"] = HEADEYE_PYTHON_STUBS;
    options.timeout = std::chrono::seconds(60);
    return RunSubprocess(argv, options);
  }

  SubprocessResult RunNode(const json& c) {
    std::vector<std::string> argv = {NodeBinary(), HEADEYE_NODE_CLIENT};
    for (const std::string& f : RequestFlags(c, "--script")) argv.push_back(f);
    for (const std::string& f : CommonFlags(c, true)) argv.push_back(f);
    SubprocessOptions options;
    options.env["NODE_PATH"] = HEADEYE_NODE_MODULES;
    options.unset = {"HEADEYE_PROTO_DIR"};
    options.timeout = std::chrono::seconds(60);
    return RunSubprocess(argv, options);
  }

  json matrix_;
  TempDir dir_;
  std::unique_ptr<TestCertificates> certificates_;
  std::map<std::string, ServerProcess> servers_;
};

// The matrix itself: every case names one shift or one script, and only
// keys the test knows, so a misspelt key cannot silently test nothing.
TEST_F(ClientMatrixTest, EveryCaseIsWellFormed) {
  ASSERT_TRUE(matrix_.contains("cases"));
  ASSERT_GE(matrix_["cases"].size(), 1u);
  const std::vector<std::string> known = {
      "name",        "shift", "script", "model", "differs_from_paper",
      "start_frame", "tls"};
  for (const json& c : matrix_["cases"]) {
    SCOPED_TRACE(c.dump());
    ASSERT_TRUE(c.contains("name") && c["name"].is_string());
    EXPECT_NE(c.contains("shift"), c.contains("script"));
    for (const auto& [key, value] : c.items()) {
      EXPECT_NE(std::find(known.begin(), known.end(), key), known.end())
          << "unknown key " << key;
    }
    if (c.contains("tls")) {
      EXPECT_TRUE(c["tls"] == "server" || c["tls"] == "mutual");
    }
    if (c.contains("differs_from_paper")) {
      EXPECT_TRUE(c.contains("model"));
    }
    if (c.contains("shift")) {
      for (const char* key : {"angle", "display_time", "fps", "mode"}) {
        EXPECT_TRUE(c["shift"].contains(key)) << key;
      }
    }
  }
}

TEST_F(ClientMatrixTest, TheThreeClientsAgreeOnEveryCase) {
  ASSERT_NO_FATAL_FAILURE(StartServers());
  for (const json& c : matrix_["cases"]) {
    const std::string name = c.value("name", "?");
    SCOPED_TRACE(name);
    const SubprocessResult cli = RunCli(c);
    ASSERT_TRUE(cli.ok()) << cli.Describe();
    const Table want = ParseCsv(cli.stdout_text);
    ASSERT_FALSE(want.rows.empty()) << "the CLI wrote no frames";
    ASSERT_EQ(want.header.rfind("index,time_s,", 0), 0u) << want.header;

    const SubprocessResult python = RunPython(c);
    ASSERT_TRUE(python.ok()) << python.Describe();
    EXPECT_EQ(Difference(want, ParseCsv(python.stdout_text), kTolerance), "")
        << "the Python client differs from the CLI";

    const SubprocessResult node = RunNode(c);
    ASSERT_TRUE(node.ok()) << node.Describe();
    EXPECT_EQ(Difference(want, ParseCsv(node.stdout_text), kTolerance), "")
        << "the Node.js client differs from the CLI";

    if (c.value("differs_from_paper", false)) {
      const SubprocessResult paper = RunCli(c, /*with_model=*/false);
      ASSERT_TRUE(paper.ok()) << paper.Describe();
      EXPECT_NE(Difference(want, ParseCsv(paper.stdout_text), kTolerance), "")
          << "--model " << c["model"] << " gave the built-in model's frames";
    }
  }
}

}  // namespace
}  // namespace headeye::testing
