// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Validation of behaviour requests and their expansion into targets. The
// numbers and their sources are in docs/model.md ("Gaze behaviours").

#include "headeye/behaviour/behaviour.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "behaviour/internal/plan.h"
#include "headeye/model/numbers.h"
#include "headeye/model/request.h"
#include "model/internal/blinks.h"

namespace headeye {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

// --- Geometry ----------------------------------------------------------------

Vec3 Sub(const Vec3& a, const Vec3& b) {
  return {a.x_m - b.x_m, a.y_m - b.y_m, a.z_m - b.z_m};
}
Vec3 Add(const Vec3& a, const Vec3& b) {
  return {a.x_m + b.x_m, a.y_m + b.y_m, a.z_m + b.z_m};
}
Vec3 Scale(const Vec3& a, double s) {
  return {a.x_m * s, a.y_m * s, a.z_m * s};
}
double Norm(const Vec3& a) {
  return std::sqrt(a.x_m * a.x_m + a.y_m * a.y_m + a.z_m * a.z_m);
}
Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {a.y_m * b.z_m - a.z_m * b.y_m, a.z_m * b.x_m - a.x_m * b.z_m,
          a.x_m * b.y_m - a.y_m * b.x_m};
}
Vec3 Unit(const Vec3& a) { return Scale(a, 1.0 / Norm(a)); }

// The direction of `p` seen from `q`, degrees, as the contract defines it.
struct Direction {
  double yaw_deg;
  double pitch_deg;
};
Direction DirectionOf(const Vec3& p, const Vec3& q) {
  const Vec3 d = Sub(p, q);
  return {std::atan2(d.x_m, d.z_m) * kDegPerRad,
          std::atan2(d.y_m, std::hypot(d.x_m, d.z_m)) * kDegPerRad};
}

Vec3 EyeMidpointOf(const GazeScript& script) {
  return script.rig.eye_midpoint.value_or(kDefaultEyeMidpoint);
}

// --- Fields ------------------------------------------------------------------

constexpr char kScriptTargetsField[] = "script.targets";
constexpr char kScriptEndTimeField[] = "script.end_time_s";
constexpr char kSpansField[] = "spans";

absl::Status FieldError(absl::string_view path, std::string message) {
  absl::Status status = absl::InvalidArgumentError(std::move(message));
  status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
  return status;
}

// Rows of kBehaviourRequestLimits by their position.
enum Row : size_t {
  kRowScriptEndTime,
  kRowSpans,
  kRowSpanStart,
  kRowSpanEnd,
  kRowTurns,
  kRowListeningShare,
  kRowSpeakingShare,
  kRowAversionChance,
  kRowPoints,
  kRowSalience,
  kRowFixationMedian,
  kRowCount,
};

}  // namespace

const FieldLimit kBehaviourRequestLimits[] = {
    {.wire_name = kScriptEndTimeField,
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = false,
     .max = kMaxScriptEndTimeS,
     .max_inclusive = true,
     .note = "required for a behaviour"},
    {.wire_name = kSpansField,
     .kind = FieldKind::kCount,
     .unit = "spans",
     .min = 1,
     .min_inclusive = true,
     .max = static_cast<double>(kMaxSpans),
     .max_inclusive = true},
    {.wire_name = "spans[k].start_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = true,
     .max = kMaxScriptEndTimeS,
     .max_inclusive = false,
     .note = "at or after the previous span's end, before end_s"},
    {.wire_name = "spans[k].end_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 0.0,
     .min_inclusive = false,
     .max = kMaxScriptEndTimeS,
     .max_inclusive = true,
     .note = "after start_s, at most script.end_time_s"},
    {.wire_name = "spans[k].conversation.turns",
     .kind = FieldKind::kCount,
     .unit = "turns",
     .min = 1,
     .min_inclusive = true,
     .max = static_cast<double>(kMaxTurns),
     .max_inclusive = true},
    {.wire_name = "spans[k].conversation.listening_face_share",
     .kind = FieldKind::kReal,
     .unit = "",
     .min = 0.65,
     .min_inclusive = true,
     .max = 0.85,
     .max_inclusive = true,
     .zero_means = "0.75"},
    {.wire_name = "spans[k].conversation.speaking_face_share",
     .kind = FieldKind::kReal,
     .unit = "",
     .min = 0.35,
     .min_inclusive = true,
     .max = 0.5,
     .max_inclusive = true,
     .zero_means = "0.42"},
    {.wire_name = "spans[k].conversation.turn_aversion_chance",
     .kind = FieldKind::kReal,
     .unit = "",
     .min = 0.6,
     .min_inclusive = true,
     .max = 1.0,
     .max_inclusive = true,
     .zero_means = "0.85"},
    {.wire_name = "spans[k].idle.points",
     .kind = FieldKind::kCount,
     .unit = "points",
     .min = 0,
     .min_inclusive = true,
     .max = static_cast<double>(kMaxPointsOfInterest),
     .max_inclusive = true},
    {.wire_name = "spans[k].idle.points[j].salience",
     .kind = FieldKind::kReal,
     .unit = "",
     .min = 0.0,
     .min_inclusive = false,
     .max = kUnbounded,
     .max_inclusive = false},
    {.wire_name = "spans[k].idle.fixation_median_s",
     .kind = FieldKind::kReal,
     .unit = "seconds",
     .min = 1.0,
     .min_inclusive = true,
     .max = 3.0,
     .max_inclusive = true,
     .zero_means = "2"},
};
const size_t kBehaviourRequestLimitCount =
    sizeof(kBehaviourRequestLimits) / sizeof(kBehaviourRequestLimits[0]);
static_assert(sizeof(kBehaviourRequestLimits) / sizeof(FieldLimit) ==
              kRowCount);

namespace {

const FieldLimit& LimitOf(Row row) { return kBehaviourRequestLimits[row]; }

std::string SpanPath(size_t k, absl::string_view rest) {
  return absl::StrCat("spans[", k, "]", rest);
}

bool FiniteVec(const Vec3& v) {
  return std::isfinite(v.x_m) && std::isfinite(v.y_m) && std::isfinite(v.z_m);
}

std::string VecText(const Vec3& v) {
  return absl::StrCat("(", FormatShortest(v.x_m), ", ", FormatShortest(v.y_m),
                      ", ", FormatShortest(v.z_m), ")");
}

// The partner's eyes: finite, [0.3, 20] m from the eye midpoint, within
// +-60 yaw and +-40 pitch, so that every face point and aversion stays
// inside the targets' ranges.
constexpr double kMinPartnerDistanceM = 0.3;
constexpr double kMaxPartnerDistanceM = 20.0;
constexpr double kMaxPartnerYawDeg = 60.0;
constexpr double kMaxPartnerPitchDeg = 40.0;

absl::Status CheckPartner(const Vec3& p, const Vec3& eye_midpoint,
                          const std::string& path) {
  const double distance = FiniteVec(p) ? Norm(Sub(p, eye_midpoint)) : NAN;
  const Direction d = DirectionOf(p, eye_midpoint);
  if (std::isfinite(distance) && distance >= kMinPartnerDistanceM &&
      distance <= kMaxPartnerDistanceM &&
      std::abs(d.yaw_deg) <= kMaxPartnerYawDeg &&
      std::abs(d.pitch_deg) <= kMaxPartnerPitchDeg) {
    return absl::OkStatus();
  }
  return FieldError(
      path,
      absl::StrCat(path,
                   " must be a finite point 0.3 to 20 m from the eye midpoint "
                   "at rest, its direction within [-60, 60] degrees of yaw "
                   "and [-40, 40] of pitch; got ",
                   VecText(p)));
}

absl::Status CheckPoint(const Vec3& p, const Vec3& eye_midpoint,
                        const std::string& path) {
  const double distance = FiniteVec(p) ? Norm(Sub(p, eye_midpoint)) : NAN;
  const Direction d = DirectionOf(p, eye_midpoint);
  if (std::isfinite(distance) && distance >= kMinPointDistanceM &&
      std::abs(d.yaw_deg) <= kMaxAbsAngleDeg &&
      std::abs(d.pitch_deg) <= kMaxAbsPitchDeg) {
    return absl::OkStatus();
  }
  return FieldError(
      path, absl::StrCat(path,
                         " must be a finite point at least 0.15 m from the "
                         "eye midpoint at rest, its direction within [-90, "
                         "90] degrees of yaw and [-60, 60] of pitch; got ",
                         VecText(p)));
}

// A conversation's shares and aversion chance, named prefix + their name.
absl::Status CheckTunables(const Conversation& c, const std::string& prefix) {
  const std::pair<Row, double> tunables[] = {
      {kRowListeningShare, c.listening_face_share},
      {kRowSpeakingShare, c.speaking_face_share},
      {kRowAversionChance, c.turn_aversion_chance}};
  for (const auto& [row, value] : tunables) {
    const std::string name(LimitOf(row).wire_name);
    const std::string path =
        prefix + name.substr(std::string("spans[k].conversation").size());
    if (absl::Status s = CheckField(LimitOf(row), path, value); !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

absl::Status CheckConversation(const Conversation& c, const BehaviourSpan& span,
                               size_t k, const Vec3& eye_midpoint) {
  if (absl::Status s = CheckPartner(c.partner_eyes, eye_midpoint,
                                    SpanPath(k, ".conversation.partner_eyes"));
      !s.ok()) {
    return s;
  }
  if (absl::Status s =
          CheckField(LimitOf(kRowTurns), SpanPath(k, ".conversation.turns"),
                     static_cast<double>(c.turns.size()));
      !s.ok()) {
    return s;
  }
  for (size_t j = 0; j < c.turns.size(); ++j) {
    const Turn& turn = c.turns[j];
    const std::string path =
        SpanPath(k, absl::StrCat(".conversation.turns[", j, "].start_s"));
    if (j == 0) {
      if (!(turn.start_s == span.start_s)) {
        return FieldError(path,
                          absl::StrCat(path, " must equal the span's start_s (",
                                       FormatShortest(span.start_s),
                                       " seconds): the first turn starts the "
                                       "conversation; got ",
                                       FormatShortest(turn.start_s)));
      }
    } else if (!(turn.start_s > c.turns[j - 1].start_s &&
                 turn.start_s < span.end_s)) {
      return FieldError(
          path, absl::StrCat(path, " must be a finite number in (",
                             FormatShortest(c.turns[j - 1].start_s), ", ",
                             FormatShortest(span.end_s),
                             ") seconds: after the previous turn's start, "
                             "before the span's end; got ",
                             FormatShortest(turn.start_s)));
    }
    if (turn.role != Role::kListening && turn.role != Role::kSpeaking) {
      const std::string role_path =
          SpanPath(k, absl::StrCat(".conversation.turns[", j, "].role"));
      return FieldError(
          role_path,
          absl::StrCat(role_path, " must be LISTENING or SPEAKING; got ",
                       static_cast<int>(turn.role)));
    }
  }
  return CheckTunables(c, SpanPath(k, ".conversation"));
}

absl::Status CheckIdle(const Idle& idle, size_t k, const Vec3& eye_midpoint) {
  if (absl::Status s =
          CheckField(LimitOf(kRowPoints), SpanPath(k, ".idle.points"),
                     static_cast<double>(idle.points.size()));
      !s.ok()) {
    return s;
  }
  for (size_t j = 0; j < idle.points.size(); ++j) {
    const std::string prefix = absl::StrCat(".idle.points[", j, "]");
    if (absl::Status s =
            CheckPoint(idle.points[j].position, eye_midpoint,
                       SpanPath(k, absl::StrCat(prefix, ".position")));
        !s.ok()) {
      return s;
    }
    if (absl::Status s =
            CheckField(LimitOf(kRowSalience),
                       SpanPath(k, absl::StrCat(prefix, ".salience")),
                       idle.points[j].salience);
        !s.ok()) {
      return s;
    }
  }
  return CheckField(LimitOf(kRowFixationMedian),
                    SpanPath(k, ".idle.fixation_median_s"),
                    idle.fixation_median_s);
}

// The draws' salt (internal::BehaviourSpanSeed).
constexpr uint64_t kBehaviourSalt = 0x6265686176696F72ULL;  // "behavior"

// --- Conversation ------------------------------------------------------------

// Durations, seconds, and angles, degrees (docs/model.md, "Gaze behaviours").
constexpr double kAversionMinS = 0.9;
constexpr double kAversionMaxS = 3.8;
constexpr double kListeningAversionMedianS = 1.0;
constexpr double kSpeakingAversionMedianS = 1.7;
constexpr double kAversionSigma = 0.45;
constexpr double kAversionMinDeg = 10.0;
constexpr double kAversionMaxDeg = 22.0;
constexpr double kDownwardJitterDeg = 15.0;
constexpr double kTurnAversionDelayMinS = 0.1;
constexpr double kTurnAversionDelayMaxS = 0.45;
constexpr double kFaceSigma = 0.5;
constexpr double kFaceMinS = 0.4;
constexpr double kFaceMaxS = 20.0;
constexpr double kScanMedianS = 0.6;
constexpr double kScanSigma = 0.3;
constexpr double kScanMinS = 0.3;
constexpr double kScanMaxS = 1.2;
// How long an aversion's start still looks like the face on the frames
// (measured: planned aversions show about this much shorter), seconds.
constexpr double kAversionLagS = 0.25;
// Role time before the face episodes are steered toward the share.
constexpr double kSteerAfterS = 10.0;
constexpr double kSteerGain = 0.3;
constexpr double kMaxLogSteer = 2.0794415416798357;  // ln 8.

double MeanOfLogNormal(double median, double sigma) {
  return median * std::exp(0.5 * sigma * sigma);
}

// A face episode's median so that face / (face + away) is the share.
double FaceMedian(double share, double aversion_median) {
  const double away = MeanOfLogNormal(aversion_median, kAversionSigma);
  const double face = share / (1.0 - share) * away;
  return face / std::exp(0.5 * kFaceSigma * kFaceSigma);
}

// One turn of a conversation. A decision at time x reads the turn's end
// only as known at x (the last of `ends` with known_s <= x): the end cuts
// what is planned past it, and it is what live sessions learn late.
class TurnPlanner {
 public:
  TurnPlanner(const internal::ConversationShape& shape, uint64_t span_seed,
              absl::Span<const internal::TurnEnd> ends, double horizon_s,
              double keep_before_s, internal::ConversationState* state,
              std::vector<GazeTarget>* out)
      : shape_(shape),
        draws_(span_seed, state->draws),
        ends_(ends),
        end_(ends.empty() ? kInfinity : ends.back().end_s),
        horizon_(horizon_s),
        keep_before_(keep_before_s),
        state_(*state),
        out_(out) {}

  // [start, end_); false if stopped at the horizon.
  bool Plan(bool speaking, double start) {
    role_ = speaking ? 1 : 0;
    double t = start;
    if (speaking && draws_.Uniform() < shape_.aversion_chance) {
      const double at = start + draws_.Uniform(kTurnAversionDelayMinS,
                                               kTurnAversionDelayMaxS);
      // Decided at the turn's start, on what is known then: the other
      // choice plans from the start.
      const internal::TurnEnd* known = KnownAt(start);
      if (known == nullptr ||
          (at < known->end_s && at + kAversionMinS <= known->back_by_s)) {
        // Until the aversion starts the gaze stays where it is; a turn
        // that ends before (learnt late) has nothing else.
        Account(start, std::min(at, end_), state_.on_face);
        if (at >= end_) {
          state_.draws = draws_.count();
          return true;
        }
        t = Avert(speaking, at);
      }
    }
    while (t < end_ && !stopped_) {
      t = FaceEpisode(speaking, t);
      if (stopped_ || t >= end_ || !CanAvert(t)) break;
      t = Avert(speaking, t);
    }
    if (t < end_ && !stopped_) Scan(t, end_);
    state_.draws = draws_.count();
    return !stopped_;
  }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  // The end as known at t; nullptr while unknown.
  const internal::TurnEnd* KnownAt(double t) const {
    const internal::TurnEnd* known = nullptr;
    for (const internal::TurnEnd& e : ends_) {
      if (e.known_s <= t) known = &e;
    }
    return known;
  }

  // Whether an aversion may start at t: always while the turn's end is
  // unknown; once it is known, if it can last its minimum before the look
  // back.
  bool CanAvert(double t) const {
    const internal::TurnEnd* known = KnownAt(t);
    return known == nullptr || t + kAversionMinS <= known->back_by_s;
  }

  void Emit(double onset_s, const Vec3& p, double planned_s) {
    if (onset_s >= horizon_) {
      stopped_ = true;
      return;
    }
    if (onset_s >= keep_before_) return;
    internal::Targets(out_).Point(onset_s, p, planned_s);
  }

  // Looks at the face from t for one episode; returns when it ends (at the
  // turn's end at the latest).
  double FaceEpisode(bool speaking, double t) {
    const int role = speaking ? 1 : 0;
    const double length =
        draws_.LogNormal(shape_.face_median[role] * Steer(role), kFaceSigma,
                         kFaceMinS, kFaceMaxS);
    const double until = std::min(t + length, end_);
    Scan(t, until);
    return until;
  }

  // Fixations among the face's three points over [t, until).
  void Scan(double t, double until) {
    Account(t, until, true);
    while (t < until && !stopped_) {
      const double d =
          draws_.LogNormal(kScanMedianS, kScanSigma, kScanMinS, kScanMaxS);
      const int next = NextFacePoint();
      Emit(t, shape_.face.points[next], d);
      state_.face_point = next;
      state_.on_face = true;
      t += d;
    }
  }

  // The next face point: never the current one, so an episode of two
  // fixations or more visits two points or more. Eyes draw the gaze more
  // than the mouth does (Vertegaal et al. 2001 report the eyes as the
  // place of attention; the mouth is scanned too).
  int NextFacePoint() {
    const double u = draws_.Uniform();
    if (!state_.on_face) return u < 0.45 ? 0 : (u < 0.9 ? 1 : 2);
    switch (state_.face_point) {
      case 0:
        return u < 0.6 ? 1 : 2;
      case 1:
        return u < 0.6 ? 0 : 2;
      default:
        return u < 0.5 ? 0 : 1;
    }
  }

  // An aversion from t, sideways or down; returns when the gaze comes back:
  // after the length drawn, or at the look back of each end learnt while
  // it lasts (but never before kAversionMinS).
  double Avert(bool speaking, double t) {
    const double length = draws_.LogNormal(
        speaking ? kSpeakingAversionMedianS : kListeningAversionMedianS,
        kAversionSigma, kAversionMinS, kAversionMaxS);
    const double amplitude = draws_.Uniform(kAversionMinDeg, kAversionMaxDeg);
    const double which = draws_.Uniform();
    const double jitter = draws_.Uniform(-1.0, 1.0);
    double back = t + length;
    for (const internal::TurnEnd& e : ends_) {
      if (back > e.known_s) {
        back = std::min(back, std::max(e.back_by_s, t + kAversionMinS));
        back = std::min(back, e.end_s);
      }
    }
    back = std::min(back, end_);
    // Axes across the line of sight: `side` horizontal (toward +X when
    // looking along +Z), `down` below it.
    const Vec3& toward = shape_.toward;
    const Vec3 up = {0.0, 1.0, 0.0};
    const Vec3 side = Unit(Cross(up, toward));
    const Vec3 down = Cross(side, toward);
    Vec3 across;
    if (which < 0.35) {
      across = side;
    } else if (which < 0.7) {
      across = Scale(side, -1.0);
    } else {
      const double phi = jitter * kDownwardJitterDeg / kDegPerRad;
      across = Add(Scale(down, std::cos(phi)), Scale(side, std::sin(phi)));
    }
    const double a = amplitude / kDegPerRad;
    const Vec3 direction =
        Add(Scale(toward, std::cos(a)), Scale(across, std::sin(a)));
    // Its display time is the length drawn, not the cut one: the cut is
    // known only later.
    Emit(t, Add(shape_.eye, Scale(direction, shape_.distance)), length);
    state_.on_face = false;
    // The frames' gaze is still on the face while the shift away starts
    // (latency and the saccade's first part), which the share counts.
    const double lag = std::min(kAversionLagS, back - t);
    Account(t, t + lag, true);
    Account(t + lag, back, false);
    return back;
  }

  // The gaze's time so far in the current role, on the face and in all.
  void Account(double from, double to, bool face) {
    if (!(to > from)) return;
    state_.total_s[role_] += to - from;
    if (face) state_.face_s[role_] += to - from;
  }

  // How much longer than the share alone says the next face episode is
  // made: a role's turn starts and ends hold the face outside the
  // alternation, in amounts the turns' lengths decide, so the factor is
  // steered (integrally) by the ratio of the target odds to the odds so
  // far, within [1/8, 8], from kSteerAfterS of the role on.
  double Steer(int role) {
    if (state_.total_s[role] >= kSteerAfterS) {
      const double share =
          std::clamp(state_.face_s[role] / state_.total_s[role], 0.02, 0.98);
      const double odds = share / (1.0 - share);
      state_.log_steer[role] =
          std::clamp(state_.log_steer[role] +
                         kSteerGain * std::log(shape_.target_odds[role] / odds),
                     -kMaxLogSteer, kMaxLogSteer);
    }
    return std::exp(state_.log_steer[role]);
  }

  const internal::ConversationShape& shape_;
  internal::Draws draws_;
  const absl::Span<const internal::TurnEnd> ends_;
  const double end_;
  const double horizon_;
  const double keep_before_;
  internal::ConversationState& state_;
  std::vector<GazeTarget>* const out_;
  int role_ = 0;
  bool stopped_ = false;
};

// --- Idle
// ----------------------------------------------------------------------

constexpr double kIdleSigma = 0.5;
constexpr double kIdleMinScale = 0.25;
constexpr double kIdleMaxScale = 4.0;
// Looking about: spreads, degrees, and the bounds of 7.2.
constexpr double kLookAboutYawSpreadDeg = 16.0;
constexpr double kLookAboutPitchSpreadDeg = 7.0;
constexpr double kLookAboutMaxYawDeg = 40.0;
constexpr double kLookAboutMaxPitchDeg = 20.0;
constexpr double kLookAboutMinShiftDeg = 4.0;
constexpr int kLookAboutTries = 8;

void PlanIdle(const Idle& idle, const BehaviourSpan& span,
              internal::Draws& draws, internal::Targets& out) {
  const double median = idle.fixation_median_s == 0.0 ? kDefaultIdleFixationS
                                                      : idle.fixation_median_s;
  const auto fixation = [&](double scale) {
    return draws.LogNormal(median * scale, kIdleSigma,
                           median * scale * kIdleMinScale,
                           median * scale * kIdleMaxScale);
  };
  const size_t n = idle.points.size();
  double t = span.start_s;
  if (n == 1) {
    out.Point(t, idle.points[0].position, median);
    return;
  }
  if (n == 0) {
    double yaw = 0.0;
    double pitch = 0.0;
    bool first = true;
    while (t < span.end_s) {
      double y = 0.0;
      double p = 0.0;
      for (int i = 0; i < kLookAboutTries; ++i) {
        y = std::clamp(kLookAboutYawSpreadDeg * draws.Normal(),
                       -kLookAboutMaxYawDeg, kLookAboutMaxYawDeg);
        p = std::clamp(kLookAboutPitchSpreadDeg * draws.Normal(),
                       -kLookAboutMaxPitchDeg, kLookAboutMaxPitchDeg);
        if (first || std::hypot(y - yaw, p - pitch) >= kLookAboutMinShiftDeg) {
          break;
        }
      }
      const double d = fixation(1.0);
      out.Angle(t, y, p, d);
      yaw = y;
      pitch = p;
      first = false;
      t += d;
    }
    return;
  }
  // Each next point is drawn by salience among the others (a shift always
  // goes somewhere new). Such a chain visits point i a fraction
  // s_i (1 - s_i) / Z of the fixations (s the salience shares, Z the sum
  // of s_j (1 - s_j)), so fixations on i last Z / (1 - s_i) times the
  // median, which makes i's share of the time s_i and keeps the mean
  // fixation's scale 1.
  double total = 0.0;
  for (const PointOfInterest& p : idle.points) total += p.salience;
  std::vector<double> share(n);
  double z = 0.0;
  for (size_t i = 0; i < n; ++i) {
    share[i] = idle.points[i].salience / total;
    z += share[i] * (1.0 - share[i]);
  }
  size_t current = n;  // None yet.
  while (t < span.end_s) {
    double mass = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (i != current) mass += share[i];
    }
    const double u = draws.Uniform() * mass;
    size_t next = n;
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      if (i == current) continue;
      sum += share[i];
      next = i;
      if (u < sum) break;
    }
    // Shares so lopsided that they round to 1 and 0 fall back to the
    // median.
    const double scale =
        z > 0.0 && share[next] < 1.0 ? z / (1.0 - share[next]) : 1.0;
    const double d = fixation(scale);
    out.Point(t, idle.points[next].position, d);
    current = next;
    t += d;
  }
}

// A model error about one of the script's own fields, named under
// "script.".
absl::Status UnderScript(absl::Status status) {
  const std::string field = InvalidField(status);
  if (field.empty()) return status;
  absl::Status named(status.code(), absl::StrCat("script.", status.message()));
  named.SetPayload(kFieldPayloadUrl,
                   absl::Cord(absl::StrCat("script.", field)));
  return named;
}

}  // namespace

FaceTriangle PartnerFace(const Vec3& partner_eyes, const Vec3& eye_midpoint) {
  const Vec3 toward = Sub(partner_eyes, eye_midpoint);
  const Vec3 up = {0.0, 1.0, 0.0};
  const Vec3 side = Unit(Cross(up, toward));
  constexpr double kHalfEyesM = 0.063 / 2.0;
  constexpr double kMouthBelowM = 0.07;
  return {{Add(partner_eyes, Scale(side, kHalfEyesM)),
           Add(partner_eyes, Scale(side, -kHalfEyesM)),
           Sub(partner_eyes, Vec3{0.0, kMouthBelowM, 0.0})}};
}

double GazeAngleToDeg(const Frame& f, const Vec3& point,
                      const Vec3& eye_midpoint) {
  const double yaw = f.head_yaw_deg / kDegPerRad;
  const double pitch = -f.head_pitch_deg / kDegPerRad;
  const Vec3& m = eye_midpoint;
  const double y1 = std::cos(pitch) * m.y_m - std::sin(pitch) * m.z_m;
  const double z1 = std::sin(pitch) * m.y_m + std::cos(pitch) * m.z_m;
  const Vec3 from = {std::cos(yaw) * m.x_m + std::sin(yaw) * z1, y1,
                     -std::sin(yaw) * m.x_m + std::cos(yaw) * z1};
  const Vec3 to = Unit(Sub(point, from));
  const double gy = f.gaze_yaw_deg / kDegPerRad;
  const double gp = f.gaze_pitch_deg / kDegPerRad;
  const double c = std::sin(gy) * std::cos(gp) * to.x_m +
                   std::sin(gp) * to.y_m + std::cos(gy) * std::cos(gp) * to.z_m;
  return std::acos(std::clamp(c, -1.0, 1.0)) * kDegPerRad;
}

absl::Status ValidateBehaviourRequest(const BehaviourRequest& request) {
  const GazeScript& script = request.script;
  if (!script.targets.empty()) {
    return FieldError(
        kScriptTargetsField,
        absl::StrCat(kScriptTargetsField,
                     " must be empty: a behaviour chooses the targets; got ",
                     script.targets.size(), " targets"));
  }
  if (absl::Status s = CheckField(LimitOf(kRowScriptEndTime),
                                  kScriptEndTimeField, script.end_time_s);
      !s.ok() || script.end_time_s == 0.0) {
    if (s.ok()) {
      s = FieldError(kScriptEndTimeField,
                     absl::StrCat(kScriptEndTimeField,
                                  " must be a finite number in (0, 3600] "
                                  "seconds (required for a behaviour); got 0"));
    }
    return s;
  }
  if (absl::Status s = CheckField(LimitOf(kRowSpans), kSpansField,
                                  static_cast<double>(request.spans.size()));
      !s.ok()) {
    return s;
  }
  const Vec3 eye = EyeMidpointOf(script);
  double previous_end = 0.0;
  for (size_t k = 0; k < request.spans.size(); ++k) {
    const BehaviourSpan& span = request.spans[k];
    const std::string start_path = SpanPath(k, ".start_s");
    if (!(std::isfinite(span.start_s) && span.start_s >= previous_end &&
          span.start_s < script.end_time_s)) {
      return FieldError(
          start_path,
          absl::StrCat(start_path, " must be a finite number in [",
                       FormatShortest(previous_end), ", ",
                       FormatShortest(script.end_time_s),
                       ") seconds: spans are sorted, do not overlap and lie "
                       "inside [0, script.end_time_s]; got ",
                       FormatShortest(span.start_s)));
    }
    const std::string end_path = SpanPath(k, ".end_s");
    if (!(std::isfinite(span.end_s) && span.end_s > span.start_s &&
          span.end_s <= script.end_time_s)) {
      return FieldError(end_path,
                        absl::StrCat(end_path, " must be a finite number in (",
                                     FormatShortest(span.start_s), ", ",
                                     FormatShortest(script.end_time_s),
                                     "] seconds: after start_s, at most "
                                     "script.end_time_s; got ",
                                     FormatShortest(span.end_s)));
    }
    previous_end = span.end_s;
    if (const auto* c = std::get_if<Conversation>(&span.kind)) {
      if (absl::Status s = CheckConversation(*c, span, k, eye); !s.ok()) {
        return s;
      }
    } else if (const auto* idle = std::get_if<Idle>(&span.kind)) {
      if (absl::Status s = CheckIdle(*idle, k, eye); !s.ok()) return s;
    } else {
      const std::string path = SpanPath(k, ".kind");
      return FieldError(
          path, absl::StrCat(path, " must be idle or conversation; got none"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<GazeScript> ExpandBehaviour(const BehaviourRequest& request,
                                           const ModelTables& tables) {
  if (absl::Status s = ValidateBehaviourRequest(request); !s.ok()) return s;
  GazeScript script = request.script;
  const Vec3 eye = EyeMidpointOf(script);
  internal::Targets out(&script.targets);
  for (size_t k = 0; k < request.spans.size(); ++k) {
    const BehaviourSpan& span = request.spans[k];
    const uint64_t span_seed = internal::BehaviourSpanSeed(script.seed, k);
    if (const auto* c = std::get_if<Conversation>(&span.kind)) {
      // Every turn's end is known kTurnNoticeS ahead, the last one's the
      // span's end.
      const internal::ConversationShape shape =
          internal::MakeConversationShape(*c, eye);
      internal::ConversationState state;
      for (size_t j = 0; j < c->turns.size(); ++j) {
        const double end =
            j + 1 < c->turns.size() ? c->turns[j + 1].start_s : span.end_s;
        const internal::TurnEnd ends[] = {internal::EndKnownAhead(end)};
        internal::PlanConversationTurn(
            shape, span_seed, c->turns[j].role == Role::kSpeaking,
            c->turns[j].start_s, ends, std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity(), &state, &script.targets);
      }
    } else {
      internal::Draws draws(span_seed, 0);
      PlanIdle(std::get<Idle>(span.kind), span, draws, out);
    }
  }
  if (script.targets.size() > kMaxScriptTargets) {
    return FieldError(
        kScriptEndTimeField,
        absl::StrCat("the behaviour chose ", script.targets.size(),
                     " targets, more than a script holds (", kMaxScriptTargets,
                     "); split the clip (script.end_time_s is ",
                     FormatShortest(script.end_time_s), " seconds)"));
  }
  if (absl::Status s = ValidateGazeScript(script, tables); !s.ok()) {
    return UnderScript(std::move(s));
  }
  return script;
}

namespace internal {

uint64_t BehaviourSpanSeed(uint64_t seed, size_t span) {
  return SplitMix64Output(seed ^ kBehaviourSalt,
                          static_cast<uint64_t>(span) + 1);
}

double Draws::Uniform() {
  return UnitIntervalOf(SplitMix64Output(seed_, ++n_));
}
double Draws::Normal() {
  const double u1 = Uniform();
  const double u2 = Uniform();
  return std::sqrt(-2.0 * std::log1p(-u1)) * std::cos(2.0 * kPi * u2);
}
double Draws::LogNormal(double median, double sigma, double lo, double hi) {
  return std::clamp(median * std::exp(sigma * Normal()), lo, hi);
}

void Targets::Point(double onset_s, const Vec3& p, double planned_s) {
  GazeTarget t;
  t.onset_s = onset_s;
  t.position = p;
  t.display_time_s = std::clamp(planned_s, 0.05, kMaxDisplayTimeS);
  Push(std::move(t));
}
void Targets::Angle(double onset_s, double yaw_deg, double pitch_deg,
                    double planned_s) {
  GazeTarget t;
  t.onset_s = onset_s;
  t.yaw_deg = yaw_deg;
  t.pitch_deg = pitch_deg;
  t.display_time_s = std::clamp(planned_s, 0.05, kMaxDisplayTimeS);
  Push(std::move(t));
}
void Targets::Push(GazeTarget t) {
  if (!out_->empty() && !(t.onset_s > out_->back().onset_s)) {
    t.onset_s = out_->back().onset_s;
    out_->back() = std::move(t);
    return;
  }
  out_->push_back(std::move(t));
}

ConversationShape MakeConversationShape(const Conversation& c,
                                        const Vec3& eye_midpoint) {
  ConversationShape shape;
  shape.eye = eye_midpoint;
  shape.face = PartnerFace(c.partner_eyes, eye_midpoint);
  shape.distance = Norm(Sub(c.partner_eyes, eye_midpoint));
  shape.toward = Unit(Sub(c.partner_eyes, eye_midpoint));
  const double listening = c.listening_face_share == 0.0
                               ? kDefaultListeningFaceShare
                               : c.listening_face_share;
  const double speaking = c.speaking_face_share == 0.0
                              ? kDefaultSpeakingFaceShare
                              : c.speaking_face_share;
  shape.aversion_chance = c.turn_aversion_chance == 0.0
                              ? kDefaultTurnAversionChance
                              : c.turn_aversion_chance;
  shape.face_median[0] = FaceMedian(listening, kListeningAversionMedianS);
  shape.face_median[1] = FaceMedian(speaking, kSpeakingAversionMedianS);
  shape.target_odds[0] = listening / (1.0 - listening);
  shape.target_odds[1] = speaking / (1.0 - speaking);
  return shape;
}

bool PlanConversationTurn(const ConversationShape& shape, uint64_t span_seed,
                          bool speaking, double start_s,
                          absl::Span<const TurnEnd> ends, double horizon_s,
                          double keep_before_s, ConversationState* state,
                          std::vector<GazeTarget>* out) {
  return TurnPlanner(shape, span_seed, ends, horizon_s, keep_before_s, state,
                     out)
      .Plan(speaking, start_s);
}

absl::Status CheckConversationFields(const Conversation& c,
                                     const Vec3& eye_midpoint,
                                     const std::string& prefix) {
  if (absl::Status s =
          CheckPartner(c.partner_eyes, eye_midpoint, prefix + ".partner_eyes");
      !s.ok()) {
    return s;
  }
  return CheckTunables(c, prefix);
}

}  // namespace internal

}  // namespace headeye
