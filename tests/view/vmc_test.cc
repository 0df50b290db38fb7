// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye play --vmc: the encoder's bundles decoded by an OSC reader written
// here from the OSC 1.0 and VMC documents (not from the encoder), then the
// real binary playing a script to a loopback UDP receiver, every bundle
// checked against the model's frames: bones, blink and times, and the pace.

#include "client/cli/commands/vmc.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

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
using ::headeye::testing::Subprocess;
using ::headeye::testing::SubprocessResult;
using ::headeye::testing::TempDir;
using ::headeye::testing::WriteFile;

constexpr char kExample[] =
    HEADEYE_SOURCE_DIR "/examples/scripts/npc-look-around.json";
constexpr double kPi = 3.14159265358979323846;

// One OSC message: its address and arguments (ints and floats as doubles,
// strings apart).
struct OscMessage {
  std::string address;
  std::string tags;
  std::vector<std::string> strings;
  std::vector<double> numbers;
};

// An OSC 1.0 bundle: "#bundle", an 8-byte time tag, then elements of an
// int32 size and a message. Returns false on any malformed byte.
bool DecodeBundle(const std::string& bytes, uint64_t* time_tag,
                  std::vector<OscMessage>* out) {
  size_t at = 0;
  auto u32 = [&](uint32_t* v) {
    if (at + 4 > bytes.size()) return false;
    *v = 0;
    for (int i = 0; i < 4; ++i) {
      *v = (*v << 8) | static_cast<unsigned char>(bytes[at + i]);
    }
    at += 4;
    return true;
  };
  auto str = [&](std::string* s, size_t end) {
    const size_t nul = bytes.find('\0', at);
    if (nul == std::string::npos || nul >= end) return false;
    *s = bytes.substr(at, nul - at);
    at = (nul + 4) & ~size_t{3};
    return at <= end;
  };
  std::string head;
  if (!str(&head, bytes.size()) || head != "#bundle") return false;
  uint32_t hi, lo;
  if (!u32(&hi) || !u32(&lo)) return false;
  *time_tag = (uint64_t{hi} << 32) | lo;
  while (at < bytes.size()) {
    uint32_t size;
    if (!u32(&size) || size % 4 != 0 || at + size > bytes.size()) return false;
    const size_t end = at + size;
    OscMessage m;
    if (!str(&m.address, end) || !str(&m.tags, end) || m.tags.empty() ||
        m.tags[0] != ',') {
      return false;
    }
    for (char tag : m.tags.substr(1)) {
      uint32_t v;
      if (tag == 's') {
        std::string s;
        if (!str(&s, end)) return false;
        m.strings.push_back(s);
      } else if (tag == 'i') {
        if (!u32(&v)) return false;
        m.numbers.push_back(static_cast<int32_t>(v));
      } else if (tag == 'f') {
        if (!u32(&v)) return false;
        float f;
        std::memcpy(&f, &v, 4);
        m.numbers.push_back(f);
      } else {
        return false;
      }
    }
    if (at != end) return false;
    out->push_back(m);
  }
  return true;
}

// What a marionette takes from one bundle.
struct VmcPose {
  double time = NAN;
  int ok = 0;
  std::map<std::string, std::array<double, 7>> bones;
  std::map<std::string, double> blend;
  bool applied = false;
  std::vector<std::string> order;  // Addresses, in order.
};

VmcPose Interpret(const std::vector<OscMessage>& messages) {
  VmcPose pose;
  for (const OscMessage& m : messages) {
    pose.order.push_back(m.address);
    if (m.address == "/VMC/Ext/T" && m.tags == ",f") {
      pose.time = m.numbers[0];
    } else if (m.address == "/VMC/Ext/OK" && m.tags == ",i") {
      pose.ok = static_cast<int>(m.numbers[0]);
    } else if (m.address == "/VMC/Ext/Bone/Pos" && m.tags == ",sfffffff") {
      std::array<double, 7> v;
      std::copy(m.numbers.begin(), m.numbers.end(), v.begin());
      pose.bones[m.strings[0]] = v;
    } else if (m.address == "/VMC/Ext/Blend/Val" && m.tags == ",sf") {
      pose.blend[m.strings[0]] = m.numbers[0];
    } else if (m.address == "/VMC/Ext/Blend/Apply" && m.tags == ",") {
      pose.applied = true;
    } else {
      ADD_FAILURE() << "unexpected message " << m.address << " " << m.tags;
    }
  }
  return pose;
}

// Rotates v by the unit quaternion q = (x, y, z, w).
std::array<double, 3> Rotate(const std::array<double, 4>& q,
                             const std::array<double, 3>& v) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  // v' = v + 2w (u x v) + 2 u x (u x v), u = (x, y, z).
  const std::array<double, 3> t = {2 * (y * v[2] - z * v[1]),
                                   2 * (z * v[0] - x * v[2]),
                                   2 * (x * v[1] - y * v[0])};
  return {v[0] + w * t[0] + (y * t[2] - z * t[1]),
          v[1] + w * t[1] + (z * t[0] - x * t[2]),
          v[2] + w * t[2] + (x * t[1] - y * t[0])};
}

// In Unity's frame (X right, Y up, Z forward, left-handed), a bone turned
// by q looks along q * (0, 0, 1); yaw to the character's left is toward
// -X, pitch up toward +Y. So a marionette shows yaw = atan2(-f.x, f.z),
// pitch = asin(f.y).
std::array<double, 2> UnityYawPitch(const std::array<double, 4>& q) {
  const std::array<double, 3> f = Rotate(q, {0, 0, 1});
  return {std::atan2(-f[0], f[2]) * 180 / kPi, std::asin(f[1]) * 180 / kPi};
}

TEST(VmcEncoderTest, HeadeyeQuaternionTurnsForwardToTheDirection) {
  for (double yaw : {-80.0, -35.0, 0.0, 10.0, 50.0}) {
    for (double pitch : {-40.0, -4.0, 0.0, 8.0, 30.0}) {
      const std::array<double, 3> f =
          Rotate(cli::HeadeyeQuaternion(yaw, pitch), {0, 0, 1});
      const double y = yaw * kPi / 180, p = pitch * kPi / 180;
      EXPECT_NEAR(f[0], std::sin(y) * std::cos(p), 1e-12);
      EXPECT_NEAR(f[1], std::sin(p), 1e-12);
      EXPECT_NEAR(f[2], std::cos(y) * std::cos(p), 1e-12);
      // No roll: the right axis stays horizontal.
      EXPECT_NEAR(Rotate(cli::HeadeyeQuaternion(yaw, pitch), {1, 0, 0})[1], 0,
                  1e-12);
      const std::array<double, 2> unity =
          UnityYawPitch(cli::UnityQuaternion(yaw, pitch));
      EXPECT_NEAR(unity[0], yaw, 1e-9);
      EXPECT_NEAR(unity[1], pitch, 1e-9);
    }
  }
}

TEST(VmcEncoderTest, BundleHoldsTheFramesMessagesInOrder) {
  Frame frame;
  frame.time_s = 1.25;
  frame.head_yaw_deg = 20;
  frame.head_pitch_deg = -5;
  frame.left_eye_yaw_deg = -12;
  frame.right_eye_yaw_deg = -9;
  frame.left_eye_pitch_deg = 3;
  frame.right_eye_pitch_deg = 4;
  frame.eyelid_closure = 0.75;
  const std::string bytes = cli::EncodeVmcBundle(frame);
  ASSERT_EQ(bytes.size() % 4, 0u);
  uint64_t time_tag = 0;
  std::vector<OscMessage> messages;
  ASSERT_TRUE(DecodeBundle(bytes, &time_tag, &messages));
  EXPECT_EQ(time_tag, 1u);
  const VmcPose pose = Interpret(messages);
  EXPECT_EQ(pose.order, (std::vector<std::string>{
                            "/VMC/Ext/OK", "/VMC/Ext/T", "/VMC/Ext/Bone/Pos",
                            "/VMC/Ext/Bone/Pos", "/VMC/Ext/Bone/Pos",
                            "/VMC/Ext/Bone/Pos", "/VMC/Ext/Blend/Val",
                            "/VMC/Ext/Blend/Val", "/VMC/Ext/Blend/Apply"}));
  EXPECT_EQ(pose.ok, 1);
  EXPECT_EQ(pose.time, 1.25);
  EXPECT_TRUE(pose.applied);
  EXPECT_EQ(pose.blend.at("Blink_L"), 0.75);
  EXPECT_EQ(pose.blend.at("Blink_R"), 0.75);
  const std::map<std::string, std::array<double, 2>> want = {
      {"Neck", {0, 0}},
      {"Head", {20, -5}},
      {"LeftEye", {-12, 3}},
      {"RightEye", {-9, 4}}};
  ASSERT_EQ(pose.bones.size(), 4u);
  for (const auto& [bone, angles] : want) {
    const std::array<double, 7>& v = pose.bones.at(bone);
    EXPECT_EQ(v[0], 0) << bone;
    EXPECT_EQ(v[1], 0) << bone;
    EXPECT_EQ(v[2], 0) << bone;
    const std::array<double, 2> got = UnityYawPitch({v[3], v[4], v[5], v[6]});
    EXPECT_NEAR(got[0], angles[0], 1e-4) << bone;  // float32 on the wire.
    EXPECT_NEAR(got[1], angles[1], 1e-4) << bone;
  }
}

std::vector<Frame> ModelFrames(const std::string& script) {
  absl::StatusOr<cli::ClipInput> clip = cli::ParseScriptClip(
      script, {}, cli::ModelChoice{DefaultModelTables(), "paper"});
  EXPECT_TRUE(clip.ok()) << clip.status();
  std::vector<Frame> frames;
  if (!clip.ok()) return frames;
  EXPECT_TRUE(client::MakeLocalClient()
                  ->SynthesizeClip(clip->source, clip->start_frame,
                                   [&](const Frame& f) {
                                     frames.push_back(f);
                                     return absl::OkStatus();
                                   })
                  .ok());
  return frames;
}

// Plays the example with blinks through `headeye play BACKEND...` to a
// loopback UDP receiver and checks every bundle against the model.
void PlayAndCheck(const std::vector<std::string>& backend,
                  const std::string& script) {
  TempDir dir;
  ASSERT_TRUE(WriteFile(dir.File("script.json"), script));
  const std::vector<Frame> frames = ModelFrames(script);
  ASSERT_GT(frames.size(), 100u);

  const int fd = socket(AF_INET, SOCK_DGRAM, 0);
  ASSERT_GE(fd, 0);
  const int buffer = 4 << 20;
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof(buffer));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)),
            0);
  socklen_t length = sizeof(address);
  ASSERT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length), 0);
  const int port = ntohs(address.sin_port);

  constexpr double kSpeed = 2;
  Subprocess play;
  std::vector<std::string> argv = {kCliPath, "play", dir.File("script.json"),
                                   "--vmc=127.0.0.1:" + std::to_string(port),
                                   "--speed=" + std::to_string(kSpeed)};
  argv.insert(argv.end(), backend.begin(), backend.end());
  ASSERT_TRUE(play.Start(argv));
  std::vector<std::string> datagrams;
  std::vector<std::chrono::steady_clock::time_point> arrivals;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (datagrams.size() < frames.size() &&
         std::chrono::steady_clock::now() < deadline) {
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, 500) <= 0) {
      if (!play.running()) break;
      continue;
    }
    std::string bytes(65536, '\0');
    const ssize_t n = recv(fd, bytes.data(), bytes.size(), 0);
    if (n <= 0) continue;
    bytes.resize(static_cast<size_t>(n));
    arrivals.push_back(std::chrono::steady_clock::now());
    datagrams.push_back(bytes);
  }
  close(fd);
  const SubprocessResult result = play.Wait(std::chrono::seconds(10));
  EXPECT_EQ(result.exit_code, 0) << result.Describe();
  ASSERT_EQ(datagrams.size(), frames.size()) << result.Describe();

  for (size_t i = 0; i < frames.size(); ++i) {
    uint64_t time_tag;
    std::vector<OscMessage> messages;
    ASSERT_TRUE(DecodeBundle(datagrams[i], &time_tag, &messages)) << i;
    const VmcPose pose = Interpret(messages);
    const Frame& f = frames[i];
    SCOPED_TRACE("frame " + std::to_string(i));
    ASSERT_EQ(pose.time, static_cast<float>(f.time_s));
    EXPECT_EQ(pose.ok, 1);
    EXPECT_TRUE(pose.applied);
    EXPECT_EQ(pose.blend.at("Blink_L"), static_cast<float>(f.eyelid_closure));
    EXPECT_EQ(pose.blend.at("Blink_R"), static_cast<float>(f.eyelid_closure));
    const std::map<std::string, std::array<double, 2>> want = {
        {"Neck", {0, 0}},
        {"Head", {f.head_yaw_deg, f.head_pitch_deg}},
        {"LeftEye", {f.left_eye_yaw_deg, f.left_eye_pitch_deg}},
        {"RightEye", {f.right_eye_yaw_deg, f.right_eye_pitch_deg}}};
    for (const auto& [bone, angles] : want) {
      const std::array<double, 7>& v = pose.bones.at(bone);
      const std::array<double, 2> got = UnityYawPitch({v[3], v[4], v[5], v[6]});
      EXPECT_NEAR(got[0], angles[0], 1e-3) << bone;
      EXPECT_NEAR(got[1], angles[1], 1e-3) << bone;
    }
  }
  // The pace: frame i goes out i / (fps * speed) s after frame 0.
  const double fps = 60;
  const double want_s = (frames.size() - 1) / (fps * kSpeed);
  const double got_s =
      std::chrono::duration<double>(arrivals.back() - arrivals.front()).count();
  EXPECT_NEAR(got_s, want_s, 0.05 + 0.02 * want_s);
  const double half_s = std::chrono::duration<double>(
                            arrivals[frames.size() / 2] - arrivals.front())
                            .count();
  EXPECT_NEAR(half_s, (frames.size() / 2) / (fps * kSpeed),
              0.05 + 0.02 * want_s);
}

// The NPC example with blinks.
std::string ExampleWithBlinks() {
  std::string script = ReadFile(kExample);
  script.insert(script.find('{') + 1, "\n  \"blinks\": true, \"seed\": 7,");
  return script;
}

TEST(VmcPlayTest, LoopbackReceiverGetsEveryFrameOnTimeLocal) {
  PlayAndCheck({"--local"}, ExampleWithBlinks());
}

// A near point: the eyes converge, so LeftEye and RightEye differ.
TEST(VmcPlayTest, EachEyeBoneHasItsOwnEyesAngles) {
  const std::string script = R"({"fps": 60, "mode": "SYNTHESIS_MODE_NATURAL",
   "targets": [{"onsetS": 0.1, "position": {"xM": 0.1, "yM": 0.0, "zM": 0.35},
   "displayTimeS": 2.0}]})";
  double vergence = 0;
  for (const Frame& f : ModelFrames(script)) {
    vergence =
        std::max(vergence, std::abs(f.left_eye_yaw_deg - f.right_eye_yaw_deg));
  }
  ASSERT_GT(vergence, 5.0);
  PlayAndCheck({"--local"}, script);
}

TEST(VmcPlayTest, LoopbackReceiverGetsEveryFrameOnTimeFromAServer) {
  headeye::testing::ServerProcess server;
  ASSERT_TRUE(server.Start());
  PlayAndCheck({"--target=" + server.target()}, ExampleWithBlinks());
}

TEST(VmcPlayTest, RefusesABadDestinationAndSpeed) {
  for (const auto& [flag, message] :
       std::vector<std::pair<std::string, std::string>>{
           {"--vmc=127.0.0.1", "--vmc: expected HOST:PORT"},
           {"--vmc=127.0.0.1:70000", "--vmc: the port must be"},
           {"--speed=0", "--speed: must be a number in (0, 100]"},
           {"--speed=abc", "--speed: must be a number in (0, 100]"}}) {
    const SubprocessResult result =
        headeye::testing::RunHeadeye({"play", kExample, "--local", flag});
    EXPECT_EQ(result.exit_code, 2) << flag << ": " << result.Describe();
    EXPECT_NE(result.stderr_text.find(message), std::string::npos)
        << flag << ": " << result.stderr_text;
  }
}

}  // namespace
}  // namespace headeye
