// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "client/cli/commands/play_command.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "client/cli/commands/vmc.h"

namespace headeye::cli {
namespace {

// A UDP socket aimed at HOST:PORT. sendto rather than connect: a
// marionette that is not listening yet makes a connected socket's later
// sends fail, where VMC expects the stream to be picked up when it starts.
class UdpTarget {
 public:
  ~UdpTarget() {
    if (fd_ >= 0) close(fd_);
    if (address_ != nullptr) freeaddrinfo(address_);
  }

  absl::Status Open(const std::string& host_port) {
    const size_t colon = host_port.rfind(':');
    if (colon == std::string::npos || colon == 0 ||
        colon + 1 == host_port.size()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--vmc: expected HOST:PORT (e.g. 127.0.0.1:39539); got '", host_port,
          "'"));
    }
    std::string host = host_port.substr(0, colon);
    if (host.size() > 2 && host.front() == '[' && host.back() == ']') {
      host = host.substr(1, host.size() - 2);
    }
    const std::string port = host_port.substr(colon + 1);
    int number = 0;
    if (!absl::SimpleAtoi(port, &number) || number < 1 || number > 65535) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--vmc: the port must be a whole number in [1, 65535]; got '", port,
          "'"));
    }
    addrinfo hints;
    std::memset(&hints, 0, sizeof(hints));
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    if (const int e =
            getaddrinfo(host.c_str(), port.c_str(), &hints, &address_);
        e != 0) {
      address_ = nullptr;
      return absl::InvalidArgumentError(absl::StrCat(
          "--vmc: cannot resolve '", host, "': ", gai_strerror(e)));
    }
    fd_ = socket(address_->ai_family, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) {
      return absl::UnavailableError(
          absl::StrCat("--vmc: cannot open a UDP socket: ", strerror(errno)));
    }
    return absl::OkStatus();
  }

  // Datagrams are fire-and-forget: a marionette that is down (ICMP
  // unreachable) or a full buffer loses this frame, not the playback.
  void Send(const std::string& bytes) {
    (void)sendto(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL,
                 address_->ai_addr, address_->ai_addrlen);
  }

 private:
  int fd_ = -1;
  addrinfo* address_ = nullptr;
};

}  // namespace

absl::StatusOr<PlayOptions> PlayOptionsFrom(const CliOptions& options,
                                            const ModelChoice& model) {
  absl::StatusOr<ScriptOverrides> overrides = ScriptOverridesFrom(options);
  if (!overrides.ok()) return overrides.status();
  PlayOptions play;
  play.path = options.script_path;
  play.overrides = *overrides;
  play.model = model;
  // The other commands' tuning flags are theirs to refuse; like the
  // other clip commands, play takes only its own.
  for (const auto& [flag, text] : options.tuning) {
    if (flag == "vmc") {
      play.vmc = text;
    } else if (flag == "speed") {
      if (!absl::SimpleAtod(text, &play.speed) || !std::isfinite(play.speed) ||
          play.speed <= 0 || play.speed > 100) {
        return absl::InvalidArgumentError(absl::StrCat(
            "--speed: must be a number in (0, 100] (the playback rate; 1 is "
            "real time); got '",
            text, "'"));
      }
    }
  }
  return play;
}

absl::Status RunPlay(const PlayOptions& options, Client& client,
                     const CommandEnv& env) {
  UdpTarget target;
  if (absl::Status s = target.Open(options.vmc); !s.ok()) return s;
  absl::StatusOr<ClipInput> clip =
      ReadScriptClip(options.path, *env.in, options.overrides, options.model);
  if (!clip.ok()) return clip.status();
  const double rate = clip->info.fps * options.speed;  // Frames a second.
  std::chrono::steady_clock::time_point start;
  bool started = false;
  uint32_t sent = 0;
  absl::Status streamed = StreamClip(client, *clip, [&](const Frame& frame) {
    // The clock starts at the first frame, so a server's latency delays
    // the whole playback instead of bunching its first frames.
    if (!started) {
      start = std::chrono::steady_clock::now();
      started = true;
    }
    const auto due =
        start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(sent / rate));
    std::this_thread::sleep_until(due);
    target.Send(EncodeVmcBundle(frame));
    ++sent;
    return absl::OkStatus();
  });
  if (!streamed.ok()) return streamed;
  *env.err << "headeye play: sent " << sent << " frames to " << options.vmc
           << "\n";
  return absl::OkStatus();
}

}  // namespace headeye::cli
