// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The pause a remote client makes before it retries a call that failed
// with UNAVAILABLE: exponential, capped, with +-20 % uniform jitter.
// Private to the client library (remote.h documents the behaviour); a
// header of its own so that tests can check the schedule without a server.

#ifndef HEADEYE_CLIENT_RETRY_BACKOFF_H_
#define HEADEYE_CLIENT_RETRY_BACKOFF_H_

#include <algorithm>
#include <cstdint>
#include <random>

#include "absl/time/time.h"

namespace headeye::client {

// The cap of the backoff's base (unless the initial backoff is longer), and
// of gRPC's own reconnect backoff (MakeChannel).
inline constexpr absl::Duration kMaxBackoff = absl::Seconds(2);

// Each pause is its base times a factor drawn uniformly from
// [1 - kBackoffJitter, 1 + kBackoffJitter). +-20 % is what gRPC jitters its
// own reconnect backoff by: the mean pause stays the documented base (so
// the schedule keeps its meaning), yet clients that lost the same server at
// the same moment spread their retries over 40 % of each step instead of
// arriving together. "Full" or "equal" jitter would spread them wider but
// halve the mean pause, and the pause here is not what finds a restarted
// server (each attempt waits for the channel to connect; remote.h).
inline constexpr double kBackoffJitter = 0.2;

class RetryBackoff {
 public:
  // `initial` > 0 (ValidateRemoteOptions checks RemoteOptions); `seed`
  // makes the jitter reproducible (a remote client seeds from
  // std::random_device).
  RetryBackoff(absl::Duration initial, uint64_t seed)
      : initial_(initial),
        cap_(std::max(initial, kMaxBackoff)),
        base_(initial),
        random_(seed) {}

  // The base of the next pause: initial, 2 x initial, 4 x initial, ...,
  // capped at max(kMaxBackoff, initial).
  absl::Duration base() const { return base_; }

  // The next pause, base() x U[0.8, 1.2); the base then doubles (to the
  // cap).
  absl::Duration Next() {
    std::uniform_real_distribution<double> factor(1.0 - kBackoffJitter,
                                                  1.0 + kBackoffJitter);
    const absl::Duration pause = base_ * factor(random_);
    base_ = std::min(base_ * 2, cap_);
    return pause;
  }

  // Back to the initial base (an attempt made progress).
  void Reset() { base_ = initial_; }

 private:
  absl::Duration initial_;
  absl::Duration cap_;
  absl::Duration base_;
  std::mt19937_64 random_;
};

}  // namespace headeye::client

#endif  // HEADEYE_CLIENT_RETRY_BACKOFF_H_
