// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye view in a real browser: the binary serves the page on a free
// loopback port (--local, or against a real headeye-server), and
// js/view_browser.mjs drives Debian's chromium, headless, through
// puppeteer-core (tools/node_modules, scripts/setup.sh's full profile).
// The reference frames come from the model in this process, so the page is
// checked against the model, not against itself.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_format.h"
#include "client/cli/cli.h"
#include "client/cli/clip.h"
#include "gtest/gtest.h"
#include "headeye/client/client.h"
#include "tests/support/programs.h"
#include "tests/support/subprocess.h"
#include "tests/support/temp_dir.h"

namespace headeye {
namespace {

using ::headeye::testing::kCliPath;
using ::headeye::testing::ReadFile;
using ::headeye::testing::RunSubprocess;
using ::headeye::testing::ServerProcess;
using ::headeye::testing::Subprocess;
using ::headeye::testing::SubprocessOptions;
using ::headeye::testing::SubprocessResult;
using ::headeye::testing::TempDir;
using ::headeye::testing::WriteFile;

// The first `name` on PATH, "" if none.
std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path == nullptr ? "" : path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

constexpr char kBrowserScript[] = HEADEYE_VIEW_TEST_DIR "/js/view_browser.mjs";
constexpr char kExample[] =
    HEADEYE_SOURCE_DIR "/examples/scripts/npc-look-around.json";

// The example with blinks on, so the lids move too.
std::string ExampleWithBlinks() {
  std::string text = ReadFile(kExample);
  const size_t brace = text.find('{');
  text.insert(brace + 1, "\n  \"blinks\": true, \"seed\": 7,");
  return text;
}

// Two points, the first 0.35 m in front and a little to the left: the
// eyes converge on it (each eye its own yaw), then turn to a far one.
constexpr char kNearPointScript[] =
    R"({"fps": 60, "mode": "SYNTHESIS_MODE_NATURAL",
 "blinks": true, "seed": 3, "targets": [
  {"onsetS": 0.2, "position": {"xM": 0.1, "yM": 0.0, "zM": 0.35}, "displayTimeS": 1.2},
  {"onsetS": 1.4, "position": {"xM": -0.3, "yM": 0.1, "zM": 1.5}, "displayTimeS": 1.2}]})";

// A 10-minute clip at 60 fps (36,001 frames): a target every 5 s.
std::string TenMinuteScript() {
  std::string text =
      "{\"fps\": 60, \"mode\": \"SYNTHESIS_MODE_NATURAL\", \"blinks\": true, "
      "\"endTimeS\": 600, \"targets\": [";
  for (int i = 0; i < 120; ++i) {
    text += (i > 0 ? "," : "");
    text += "{\"onsetS\": " + std::to_string(5 * i) +
            ", \"yawDeg\": " + std::to_string((i * 37) % 81 - 40) +
            ", \"pitchDeg\": " + std::to_string((i * 13) % 21 - 10) +
            ", \"displayTimeS\": 2}";
  }
  return text + "]}";
}

// The model's frames for a script, as JSON for the browser script:
// {"fps": F, "frames": [{field: value, ...}]} with every field the page
// reads, numbers in shortest round-trip form.
std::string ReferenceJson(const std::string& script) {
  absl::StatusOr<cli::ClipInput> clip = cli::ParseScriptClip(
      script, {}, cli::ModelChoice{DefaultModelTables(), "paper"});
  EXPECT_TRUE(clip.ok()) << clip.status();
  if (!clip.ok()) return "";
  std::unique_ptr<client::Client> local = client::MakeLocalClient();
  std::string json =
      "{\"fps\":" + absl::StrFormat("%.17g", clip->info.fps) + ",\"frames\":[";
  bool first = true;
  const absl::Status status = local->SynthesizeClip(
      clip->source, clip->start_frame, [&](const Frame& f) {
        auto number = [](double v) { return absl::StrFormat("%.17g", v); };
        json += first ? "" : ",";
        first = false;
        json += "{\"index\":" + std::to_string(f.index) +
                ",\"time_s\":" + number(f.time_s) +
                ",\"head_yaw_deg\":" + number(f.head_yaw_deg) +
                ",\"head_pitch_deg\":" + number(f.head_pitch_deg) +
                ",\"eye_yaw_deg\":" + number(f.eye_yaw_deg) +
                ",\"eye_pitch_deg\":" + number(f.eye_pitch_deg) +
                ",\"left_eye_yaw_deg\":" + number(f.left_eye_yaw_deg) +
                ",\"right_eye_yaw_deg\":" + number(f.right_eye_yaw_deg) +
                ",\"left_eye_pitch_deg\":" + number(f.left_eye_pitch_deg) +
                ",\"right_eye_pitch_deg\":" + number(f.right_eye_pitch_deg) +
                ",\"eyelid_closure\":" + number(f.eyelid_closure) +
                ",\"upper_lid_deg\":" + number(f.upper_lid_deg) +
                ",\"eye_phase\":\"" + std::string(EyePhaseName(f.eye_phase)) +
                "\"}";
        return absl::OkStatus();
      });
  EXPECT_TRUE(status.ok()) << status;
  return json + "]}";
}

// `headeye view FLAGS...` on 127.0.0.1, port 0; url() once it serves.
class ViewProcess {
 public:
  bool Start(const std::vector<std::string>& flags) {
    std::vector<std::string> argv = {kCliPath, "view", "--listen=127.0.0.1:0"};
    argv.insert(argv.end(), flags.begin(), flags.end());
    if (!process_.Start(argv)) {
      ADD_FAILURE() << "cannot start headeye view: " << process_.spawn_error();
      return false;
    }
    const std::regex serving("serving (http://127\\.0\\.0\\.1:[0-9]+/)");
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < deadline) {
      std::smatch match;
      const std::string err = process_.StderrSoFar();
      if (std::regex_search(err, match, serving)) {
        url_ = match[1];
        return true;
      }
      if (!process_.running()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ADD_FAILURE() << "headeye view did not start; stderr: "
                  << process_.StderrSoFar();
    return false;
  }

  // Stops it as Ctrl-C does; it must exit 0.
  void Stop() {
    process_.Kill(SIGINT);
    const SubprocessResult result = process_.Wait(std::chrono::seconds(10));
    EXPECT_EQ(result.exit_code, 0) << result.Describe();
  }

  const std::string& url() const { return url_; }

 private:
  Subprocess process_;
  std::string url_;
};

// One HTTP/1.1 exchange with 127.0.0.1:port ("Connection: close"): the
// status line's code and the body.
struct HttpReply {
  int status = 0;
  std::string body;
};
HttpReply Http(int port, const std::string& method, const std::string& path,
               const std::string& body = "",
               const std::string& host = "127.0.0.1") {
  HttpReply reply;
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) !=
      0) {
    close(fd);
    ADD_FAILURE() << "cannot connect to port " << port;
    return reply;
  }
  const std::string request =
      method + " " + path + " HTTP/1.1\r\nHost: " + host + ":" +
      std::to_string(port) + "\r\nConnection: close\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  (void)send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string text;
  char buffer[65536];
  for (ssize_t n; (n = recv(fd, buffer, sizeof(buffer), 0)) > 0;) {
    text.append(buffer, static_cast<size_t>(n));
  }
  close(fd);
  if (text.rfind("HTTP/1.1 ", 0) == 0) reply.status = std::atoi(&text[9]);
  const size_t split = text.find("\r\n\r\n");
  if (split != std::string::npos) reply.body = text.substr(split + 4);
  return reply;
}

int PortOf(const std::string& url) {
  return std::atoi(url.substr(url.rfind(':') + 1).c_str());
}

TEST(ViewCommandTest, RefusesAnAssetsDirWithoutThePage) {
  TempDir dir;
  const SubprocessResult result = headeye::testing::RunHeadeye(
      {"view", "--local", "--listen=127.0.0.1:0", "--assets=" + dir.path()});
  EXPECT_EQ(result.exit_code, 2) << result.Describe();
  EXPECT_NE(
      result.stderr_text.find("--assets: " + dir.path() + " has no index.html"),
      std::string::npos)
      << result.stderr_text;
}

TEST(ViewCommandTest, RefusesAnAddressItCannotListenOn) {
  const SubprocessResult result = headeye::testing::RunHeadeye(
      {"view", "--local", "--listen=192.0.2.1:8080"});
  EXPECT_EQ(result.exit_code, 1) << result.Describe();
  EXPECT_NE(result.stderr_text.find("--listen: cannot listen on 192.0.2.1"),
            std::string::npos)
      << result.stderr_text;
}

// The tool's HTTP side without a browser: what it refuses, and the
// answers the page builds on.
TEST(ViewHttpTest, RefusesWhatThePageNeverAsks) {
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  const int port = PortOf(view.url());
  EXPECT_EQ(Http(port, "GET", "/api/script").status, 405);
  EXPECT_EQ(Http(port, "POST", "/api/models").status, 405);
  EXPECT_EQ(Http(port, "GET", "/nothing.js").status, 404);
  EXPECT_EQ(Http(port, "GET", "/../../etc/passwd").status, 404);
  EXPECT_EQ(Http(port, "GET", "/examples/../../etc/passwd").status, 404);
  EXPECT_EQ(Http(port, "GET", "/.hidden").status, 404);
  // A name other than a loopback one (a DNS name rebound to 127.0.0.1).
  EXPECT_EQ(Http(port, "GET", "/", "", "attacker.example").status, 403);
  const HttpReply bad = Http(
      port, "POST", "/api/script?mode=sideways",
      "{\"fps\": 60, \"targets\": [{\"yawDeg\": 10, \"displayTimeS\": 1}]}");
  EXPECT_EQ(bad.status, 400);
  EXPECT_NE(bad.body.find("--mode"), std::string::npos) << bad.body;
  const HttpReply trailing =
      Http(port, "POST", "/api/script", "{\"fps\": 60,}");
  EXPECT_EQ(trailing.status, 400);
  EXPECT_NE(trailing.body.find("\"error\":\"script: "), std::string::npos)
      << trailing.body;
  view.Stop();
}

TEST(ViewHttpTest, ServesThePageExamplesModelsAndFrames) {
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  const int port = PortOf(view.url());
  const HttpReply page = Http(port, "GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("viewer.js"), std::string::npos);
  EXPECT_EQ(Http(port, "GET", "/three.module.js").status, 200);
  const HttpReply examples = Http(port, "GET", "/api/examples");
  EXPECT_EQ(examples.status, 200);
  EXPECT_NE(examples.body.find("\"name\":\"npc-look-around.json\""),
            std::string::npos);
  const HttpReply models = Http(port, "GET", "/api/models");
  EXPECT_EQ(models.body,
            "{\"local\":true,\"models\":[{\"name\":\"paper\",\"sha256\":"
            "\"\",\"description\":\"the built-in tables, in process\"}]}");
  // The frames: the format's header, then 20 columns of N doubles.
  const HttpReply frames =
      Http(port, "POST", "/api/script", ReadFile(kExample));
  ASSERT_EQ(frames.status, 200);
  ASSERT_GT(frames.body.size(), 8u);
  EXPECT_EQ(frames.body.substr(0, 4), "HEF1");
  uint32_t header = 0;
  for (int i = 3; i >= 0; --i) {
    header = (header << 8) | static_cast<unsigned char>(frames.body[4 + i]);
  }
  EXPECT_EQ(header % 8, 0u);
  const std::string json = frames.body.substr(8, header);
  EXPECT_NE(json.find("\"count\":247,\"fps\":60,"), std::string::npos) << json;
  EXPECT_EQ(frames.body.size(), 8 + header + 20 * 247 * 8);
  view.Stop();
}

class ViewBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    node_ = FindOnPath("node");
    ASSERT_FALSE(node_.empty())
        << "node is not on PATH; scripts/setup.sh installs it";
    ASSERT_FALSE(ReadFile(std::string(HEADEYE_TOOLS_DIR) +
                          "/node_modules/puppeteer-core/package.json")
                     .empty())
        << "tools/node_modules has no puppeteer-core; run scripts/setup.sh";
    ASSERT_EQ(access("/usr/bin/chromium", X_OK), 0)
        << "no /usr/bin/chromium; scripts/setup.sh installs Debian's chromium";
  }

  // Runs one case of the browser script against `url`; its JSON line.
  std::string Browser(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {node_, kBrowserScript};
    argv.insert(argv.end(), args.begin(), args.end());
    SubprocessOptions options;
    options.timeout = std::chrono::milliseconds(120000);
    const SubprocessResult result = RunSubprocess(argv, options);
    EXPECT_TRUE(result.ok())
        << result.Describe() << "\nstdout: " << result.stdout_text;
    return result.stdout_text;
  }

  std::string node_;
  TempDir dir_;
};

TEST_F(ViewBrowserTest, PoseEqualsTheFramesLocal) {
  const std::string script = ExampleWithBlinks();
  ASSERT_TRUE(WriteFile(dir_.File("script.json"), script));
  ASSERT_TRUE(WriteFile(dir_.File("reference.json"), ReferenceJson(script)));
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  std::cout << Browser({"pose", view.url(), dir_.File("script.json"),
                        dir_.File("reference.json")});
  view.Stop();
}

// Converging eyes: the page turns each eye by its own channels.
TEST_F(ViewBrowserTest, PoseEqualsTheFramesOfConvergingEyes) {
  const std::string script = kNearPointScript;
  const std::string reference = ReferenceJson(script);
  // The clip has vergence, so the left and right eyes' columns differ and
  // a page that mixed them up would fail.
  std::unique_ptr<client::Client> local = client::MakeLocalClient();
  absl::StatusOr<cli::ClipInput> clip = cli::ParseScriptClip(
      script, {}, cli::ModelChoice{DefaultModelTables(), "paper"});
  ASSERT_TRUE(clip.ok()) << clip.status();
  double vergence = 0;
  ASSERT_TRUE(local
                  ->SynthesizeClip(
                      clip->source, clip->start_frame,
                      [&](const Frame& f) {
                        vergence = std::max(
                            vergence,
                            std::abs(f.left_eye_yaw_deg - f.right_eye_yaw_deg));
                        return absl::OkStatus();
                      })
                  .ok());
  ASSERT_GT(vergence, 5.0);
  ASSERT_TRUE(WriteFile(dir_.File("script.json"), script));
  ASSERT_TRUE(WriteFile(dir_.File("reference.json"), reference));
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  std::cout << Browser({"pose", view.url(), dir_.File("script.json"),
                        dir_.File("reference.json")});
  view.Stop();
}

TEST_F(ViewBrowserTest, PoseEqualsTheFramesFromAServer) {
  ServerProcess server;
  ASSERT_TRUE(server.Start());
  const std::string script = ExampleWithBlinks();
  ASSERT_TRUE(WriteFile(dir_.File("script.json"), script));
  ASSERT_TRUE(WriteFile(dir_.File("reference.json"), ReferenceJson(script)));
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--target=" + server.target()}));
  std::cout << Browser({"pose", view.url(), dir_.File("script.json"),
                        dir_.File("reference.json")});
  view.Stop();
}

// Before the first shift (0.2 s) the eyes look 8 deg left of the head;
// at 1.0 s the saccade to 35 deg right is over and the head has not begun
// to follow (its latency). HEADEYE_VIEW_SCREENSHOTS=DIR keeps the PNGs
// (docs/img's come from here).
TEST_F(ViewBrowserTest, ScreenshotsDifferWhereTheEyesMoved) {
  ASSERT_TRUE(WriteFile(dir_.File("script.json"), ExampleWithBlinks()));
  const char* keep = std::getenv("HEADEYE_VIEW_SCREENSHOTS");
  const std::string out =
      keep != nullptr && *keep != '\0' ? std::string(keep) : dir_.File("png");
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  std::cout << Browser(
      {"screenshots", view.url(), dir_.File("script.json"), "0.2", "1.0", out});
  view.Stop();
  EXPECT_FALSE(ReadFile(out + "/view-a.png").empty());
  EXPECT_FALSE(ReadFile(out + "/view-b.png").empty());
}

TEST_F(ViewBrowserTest, ScrubPlayPauseSpeedAndLoop) {
  ASSERT_TRUE(WriteFile(dir_.File("script.json"), ExampleWithBlinks()));
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  std::cout << Browser({"controls", view.url(), dir_.File("script.json")});
  view.Stop();
}

TEST_F(ViewBrowserTest, BadScriptShowsItsFieldPath) {
  ASSERT_TRUE(
      WriteFile(dir_.File("bad.json"),
                "{\"fps\": 60, \"targets\": [{\"onsetS\": 0, \"yawDeg\": 10, "
                "\"displayTimeS\": 1}, {\"onsetS\": 1, \"yawDeg\": 200, "
                "\"displayTimeS\": 1}]}"));
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  std::cout << Browser(
      {"bad-script", view.url(), dir_.File("bad.json"), "targets[1].yaw_deg"});
  view.Stop();
}

// The page opens and shows a 10-minute clip at 60 fps within 2 s on
// loopback (synthesis, transfer, decoding and the curves included).
TEST_F(ViewBrowserTest, TenMinuteClipLoadsWithinTwoSeconds) {
  ASSERT_TRUE(WriteFile(dir_.File("long.json"), TenMinuteScript()));
  ViewProcess view;
  ASSERT_TRUE(view.Start({"--local"}));
  std::cout << Browser(
      {"load-time", view.url(), dir_.File("long.json"),
       // The sanitizer builds' binaries are slower by this factor.
       std::to_string(2000 * headeye::testing::TestTimeScale())});
  view.Stop();
}

}  // namespace
}  // namespace headeye
