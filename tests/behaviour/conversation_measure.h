// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// What the behaviour tests measure on a conversation: the gaze a script's
// targets ask for or its frames show, sampled at the frames' times, and
// section 7.1's statistics of it over a long seeded dialogue.

#ifndef HEADEYE_TESTS_BEHAVIOUR_CONVERSATION_MEASURE_H_
#define HEADEYE_TESTS_BEHAVIOUR_CONVERSATION_MEASURE_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "gtest/gtest.h"
#include "headeye/behaviour/behaviour.h"
#include "headeye/model/clip.h"
#include "headeye/model/script.h"
#include "tests/support/test_random.h"

namespace headeye::behaviour_test {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180.0;
constexpr double kFps = 60.0;

using InputRandom = ::headeye::testing::TestRandom;

struct Dir3 {
  double x, y, z;
};
inline Dir3 DirOf(double yaw_deg, double pitch_deg) {
  const double y = yaw_deg * kRad;
  const double p = pitch_deg * kRad;
  return {std::sin(y) * std::cos(p), std::sin(p), std::cos(y) * std::cos(p)};
}
inline Dir3 Toward(const Vec3& p, const Vec3& q) {
  Dir3 d{p.x_m - q.x_m, p.y_m - q.y_m, p.z_m - q.z_m};
  const double n = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  return {d.x / n, d.y / n, d.z / n};
}
inline double AngleDeg(const Dir3& a, const Dir3& b) {
  const double c = std::clamp(a.x * b.x + a.y * b.y + a.z * b.z, -1.0, 1.0);
  return std::acos(c) / kRad;
}

// The eye midpoint at a frame's head pose (R = Ry(yaw) Rx(-pitch)).
inline Vec3 MidpointAt(const Vec3& m, double head_yaw_deg,
                       double head_pitch_deg) {
  const double y = head_yaw_deg * kRad;
  const double p = -head_pitch_deg * kRad;
  // Rx(p) then Ry(y).
  const double x1 = m.x_m;
  const double y1 = std::cos(p) * m.y_m - std::sin(p) * m.z_m;
  const double z1 = std::sin(p) * m.y_m + std::cos(p) * m.z_m;
  return {std::cos(y) * x1 + std::sin(y) * z1, y1,
          -std::sin(y) * x1 + std::cos(y) * z1};
}

// Where the gaze is at each sample i (time i / fps), and from where.
struct Sample {
  double t;
  Dir3 gaze;
  Vec3 from;  // The eye midpoint.
};

// The gaze the targets ask for: the current target's direction from the
// eye midpoint at rest (straight ahead before the first onset).
inline std::vector<Sample> TargetTrack(const GazeScript& s) {
  const Vec3 m = s.rig.eye_midpoint.value_or(kDefaultEyeMidpoint);
  const size_t n = static_cast<size_t>(std::ceil(s.end_time_s * kFps)) + 1;
  std::vector<Sample> out(n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / kFps;
    while (k < s.targets.size() && s.targets[k].onset_s <= t) ++k;
    Dir3 g{0, 0, 1};
    if (k > 0) {
      const GazeTarget& target = s.targets[k - 1];
      g = target.position ? Toward(*target.position, m)
                          : DirOf(target.yaw_deg, target.pitch_deg);
    }
    out[i] = {t, g, m};
  }
  return out;
}

// The synthesized frames' gaze.
inline std::vector<Sample> FrameTrack(const GazeScript& s) {
  absl::StatusOr<Clip> clip = Clip::Make(s);
  EXPECT_TRUE(clip.ok()) << clip.status();
  if (!clip.ok()) return {};
  std::vector<Frame> frames(clip->frame_count());
  clip->Evaluate(0, absl::MakeSpan(frames));
  const Vec3 m = s.rig.eye_midpoint.value_or(kDefaultEyeMidpoint);
  std::vector<Sample> out(frames.size());
  for (size_t i = 0; i < frames.size(); ++i) {
    const Frame& f = frames[i];
    out[i] = {f.time_s, DirOf(f.gaze_yaw_deg, f.gaze_pitch_deg),
              MidpointAt(m, f.head_yaw_deg, f.head_pitch_deg)};
  }
  return out;
}

enum class Measure { kTargets, kFrames };

inline const char* NameOf(Measure m) {
  switch (m) {
    case Measure::kTargets:
      return "targets";
    case Measure::kFrames:
      return "frames";
  }
  return "";
}

inline std::vector<Sample> Track(const GazeScript& s, Measure m) {
  switch (m) {
    case Measure::kTargets:
      return TargetTrack(s);
    case Measure::kFrames:
      return FrameTrack(s);
  }
  return {};
}

// --- A long conversation ------------------------------------------------

inline const Vec3 kPartner = {0.25, 0.12, 1.5};

struct Dialogue {
  BehaviourRequest request;
  std::vector<Turn> turns;
  double end_s;
};

// Alternating turns of 1-12 s (drawn) until each role has ten minutes.
inline Dialogue LongDialogue(uint64_t seed) {
  InputRandom random(seed);
  Dialogue d;
  double t = 0.0;
  double spoken[2] = {0, 0};
  Role role = Role::kListening;
  while (spoken[0] < 600.0 || spoken[1] < 600.0) {
    const double length = random.Uniform(1.0, 12.0);
    d.turns.push_back({t, role});
    spoken[role == Role::kSpeaking ? 1 : 0] += length;
    t += length;
    role = role == Role::kSpeaking ? Role::kListening : Role::kSpeaking;
  }
  d.end_s = t;
  d.request.script.fps = kFps;
  d.request.script.mode = SynthesisMode::kNatural;
  d.request.script.end_time_s = t;
  d.request.script.seed = seed;
  d.request.script.blinks = true;
  Conversation c;
  c.partner_eyes = kPartner;
  c.turns = d.turns;
  BehaviourSpan span;
  span.start_s = 0;
  span.end_s = t;
  span.kind = c;
  d.request.spans = {span};
  return d;
}

struct ConversationStats {
  double face_share[2] = {0, 0};  // Listening, speaking.
  size_t long_speaking_turns = 0;
  size_t begin_with_aversion = 0;
  size_t end_on_face = 0;
  std::vector<double> aversion_s;
  std::vector<double> aversion_deg;
  size_t upward_aversions = 0;
  size_t long_face_episodes = 0;
  size_t scanned_episodes = 0;
};

inline ConversationStats MeasureConversation(const Dialogue& d,
                                             const std::vector<Sample>& track) {
  ConversationStats st;
  const FaceTriangle face = PartnerFace(
      kPartner,
      d.request.script.rig.eye_midpoint.value_or(kDefaultEyeMidpoint));
  std::vector<char> on(track.size());
  std::vector<int> nearest(track.size(), -1);
  for (size_t i = 0; i < track.size(); ++i) {
    const Dir3 to_partner = Toward(kPartner, track[i].from);
    on[i] = AngleDeg(track[i].gaze, to_partner) <= 4.0;
    // A face point is fixated when the gaze is within 0.6 degrees of it.
    for (int p = 0; p < 3; ++p) {
      if (AngleDeg(track[i].gaze, Toward(face.points[p], track[i].from)) <=
          0.6) {
        nearest[i] = p;
      }
    }
  }
  const auto index = [&](double t) {
    return std::min(track.size() - 1,
                    static_cast<size_t>(std::max(0.0, std::ceil(t * kFps))));
  };
  double time[2] = {0, 0};
  double on_time[2] = {0, 0};
  for (size_t j = 0; j < d.turns.size(); ++j) {
    const double start = d.turns[j].start_s;
    const double end =
        j + 1 < d.turns.size() ? d.turns[j + 1].start_s : d.end_s;
    const int role = d.turns[j].role == Role::kSpeaking ? 1 : 0;
    for (size_t i = index(start); i < index(end); ++i) {
      time[role] += 1;
      on_time[role] += on[i];
    }
    if (role == 1 && end - start > 2.0) {
      ++st.long_speaking_turns;
      bool averted = false;
      for (size_t i = index(start); i < index(start + 1.0); ++i) {
        averted |= !on[i];
      }
      st.begin_with_aversion += averted;
      bool face_at_end = true;
      for (size_t i = index(end - 0.5); i < index(end); ++i) {
        face_at_end &= on[i] != 0;
      }
      st.end_on_face += face_at_end;
    }
  }
  for (int r = 0; r < 2; ++r) st.face_share[r] = on_time[r] / time[r];
  // Episodes: maximal runs on and off the face, the first one (before the
  // gaze first reaches the face) left out, as is the last (cut by the end).
  size_t i = 0;
  while (i < track.size() && !on[i]) ++i;
  while (i < track.size()) {
    size_t j = i;
    while (j < track.size() && on[j] == on[i]) ++j;
    if (j == track.size()) break;
    const double length = static_cast<double>(j - i) / kFps;
    if (on[i]) {
      if (length > 2.0) {
        ++st.long_face_episodes;
        std::set<int> seen;
        // A point counts when held for 100 ms.
        size_t run = 0;
        for (size_t k = i; k < j; ++k) {
          run = (k > i && nearest[k] == nearest[k - 1]) ? run + 1 : 1;
          if (nearest[k] >= 0 && run >= static_cast<size_t>(0.1 * kFps)) {
            seen.insert(nearest[k]);
          }
        }
        st.scanned_episodes += seen.size() >= 2;
      }
    } else {
      st.aversion_s.push_back(length);
      // The aversion's direction: the sample of the run farthest from the
      // partner.
      double widest = 0.0;
      size_t at = i;
      for (size_t k = i; k < j; ++k) {
        const double a =
            AngleDeg(track[k].gaze, Toward(kPartner, track[k].from));
        if (a > widest) {
          widest = a;
          at = k;
        }
      }
      st.aversion_deg.push_back(widest);
      const Dir3 to_partner = Toward(kPartner, track[at].from);
      const double rise = std::asin(track[at].gaze.y) - std::asin(to_partner.y);
      st.upward_aversions += rise / kRad > 2.0;
    }
    i = j;
  }
  return st;
}

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

}  // namespace headeye::behaviour_test

#endif  // HEADEYE_TESTS_BEHAVIOUR_CONVERSATION_MEASURE_H_
