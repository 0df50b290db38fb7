// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The calibration recordings parser (calibration/include/headeye/
// calibration/recordings.h): the input is the three files' text, trials.csv,
// eye.csv and head.csv, separated by the first two NUL bytes (missing ones
// leave the later files empty), through ParseRecordings. Besides the
// sanitizers' checks, it traps when:
//  - a refusal is not INVALID_ARGUMENT naming the file it is about (and,
//    past the header, its line);
//  - accepted recordings break what the header promises: trial ids unique
//    and non-empty, angle_deg in [-90, 90], display_time_s > 0, every
//    number finite, each trial's samples in strictly increasing time,
//    x_px 0 for an invalid eye sample, line the trial's line in trials.csv;
//  - the documented round trip fails: FormatRecordings, then
//    ParseRecordings, gives equal recordings (every field, doubles bit for
//    bit; the line numbers are those of the written file) and formatting
//    those again gives the same text.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "headeye/calibration/recordings.h"
#include "tests/support/same_bits.h"

namespace {

using headeye::calibration::EyeSample;
using headeye::calibration::HeadSample;
using headeye::calibration::Recordings;
using headeye::calibration::TrialRecording;

void Check(bool condition) {
  if (!condition) __builtin_trap();
}

using headeye::testing::SameBits;

bool SameRecordings(const Recordings& a, const Recordings& b) {
  if (a.trials.size() != b.trials.size()) return false;
  for (size_t t = 0; t < a.trials.size(); ++t) {
    const TrialRecording& x = a.trials[t];
    const TrialRecording& y = b.trials[t];
    if (x.info.id != y.info.id || x.info.subject != y.info.subject ||
        x.info.set != y.info.set ||
        !SameBits(x.info.angle_deg, y.info.angle_deg) ||
        !SameBits(x.info.display_time_s, y.info.display_time_s) ||
        x.eye.size() != y.eye.size() || x.head.size() != y.head.size()) {
      return false;
    }
    for (size_t i = 0; i < x.eye.size(); ++i) {
      const EyeSample& p = x.eye[i];
      const EyeSample& q = y.eye[i];
      if (!SameBits(p.time_s, q.time_s) || !SameBits(p.x_px, q.x_px) ||
          p.valid != q.valid) {
        return false;
      }
    }
    for (size_t i = 0; i < x.head.size(); ++i) {
      const HeadSample& p = x.head[i];
      const HeadSample& q = y.head[i];
      if (!SameBits(p.time_s, q.time_s)) return false;
      for (int m = 0; m < 4; ++m) {
        if (!SameBits(p.markers[m].x, q.markers[m].x) ||
            !SameBits(p.markers[m].y, q.markers[m].y) ||
            !SameBits(p.markers[m].z, q.markers[m].z)) {
          return false;
        }
      }
    }
  }
  return true;
}

// What ParseRecordings promises of what it accepts.
void CheckAccepted(const Recordings& r) {
  std::set<std::string> ids;
  int previous_line = 0;
  for (const TrialRecording& trial : r.trials) {
    Check(!trial.info.id.empty() && ids.insert(trial.info.id).second);
    Check(trial.info.angle_deg >= -90 && trial.info.angle_deg <= 90);
    Check(std::isfinite(trial.info.display_time_s) &&
          trial.info.display_time_s > 0);
    Check(trial.info.line > previous_line);
    previous_line = trial.info.line;
    for (size_t i = 0; i < trial.eye.size(); ++i) {
      const EyeSample& s = trial.eye[i];
      Check(std::isfinite(s.time_s) && std::isfinite(s.x_px));
      Check(s.valid || SameBits(s.x_px, 0.0));
      Check(i == 0 || s.time_s > trial.eye[i - 1].time_s);
    }
    for (size_t i = 0; i < trial.head.size(); ++i) {
      const HeadSample& s = trial.head[i];
      Check(std::isfinite(s.time_s));
      for (const auto& m : s.markers) {
        Check(std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.z));
      }
      Check(i == 0 || s.time_s > trial.head[i - 1].time_s);
    }
  }
}

absl::StatusOr<Recordings> Parse(const std::string& trials,
                                 const std::string& eye,
                                 const std::string& head) {
  return headeye::calibration::ParseRecordings(trials, eye, head, "trials.csv",
                                               "eye.csv", "head.csv");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::string files[3];
  size_t from = 0;
  for (int f = 0; f < 3 && from <= input.size(); ++f) {
    const size_t nul = f < 2 ? input.find('\0', from) : std::string_view::npos;
    const size_t end = nul == std::string_view::npos ? input.size() : nul;
    files[f] = std::string(input.substr(from, end - from));
    from = end + 1;
  }

  const absl::StatusOr<Recordings> parsed = Parse(files[0], files[1], files[2]);
  if (!parsed.ok()) {
    Check(parsed.status().code() == absl::StatusCode::kInvalidArgument);
    const std::string message(parsed.status().message());
    Check(message.rfind("trials.csv", 0) == 0 ||
          message.rfind("eye.csv", 0) == 0 ||
          message.rfind("head.csv", 0) == 0);
    Check(message.find(" line ") != std::string::npos ||
          message.find(": no header row") != std::string::npos);
    return 0;
  }
  CheckAccepted(*parsed);

  const headeye::calibration::RecordingsText text =
      headeye::calibration::FormatRecordings(*parsed);
  const absl::StatusOr<Recordings> again =
      Parse(text.trials, text.eye, text.head);
  Check(again.ok());
  Check(SameRecordings(*again, *parsed));
  // The written trials.csv has its header on line 1 and trial k on k + 2.
  for (size_t t = 0; t < again->trials.size(); ++t) {
    Check(again->trials[t].info.line == static_cast<int>(t) + 2);
  }
  const headeye::calibration::RecordingsText text_again =
      headeye::calibration::FormatRecordings(*again);
  Check(text_again.trials == text.trials && text_again.eye == text.eye &&
        text_again.head == text.head);
  return 0;
}
