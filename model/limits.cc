// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/model/limits.h"

#include <cmath>
#include <string>

#include "absl/strings/cord.h"
#include "absl/strings/str_cat.h"
#include "headeye/model/numbers.h"
#include "headeye/model/request.h"

namespace headeye {
namespace {

// The row's bounds in degrees (scaled by the range where the row says so).
struct Bounds {
  double min, max;
};
Bounds BoundsOf(const FieldLimit& limit, double oculomotor_range_deg) {
  if (limit.range_scale > 0) {
    // min * (scale * OMR): with min = -1 exactly the negated semi-axis.
    const double semi_axis = limit.range_scale * oculomotor_range_deg;
    return {limit.min * semi_axis, limit.max * semi_axis};
  }
  return {limit.min, limit.max};
}

absl::Status WithField(absl::Status status, absl::string_view path) {
  status.SetPayload(kFieldPayloadUrl, absl::Cord(path));
  return status;
}

}  // namespace

std::string RangeText(const FieldLimit& limit, double oculomotor_range_deg) {
  const Bounds b = BoundsOf(limit, oculomotor_range_deg);
  std::string text;
  switch (limit.kind) {
    case FieldKind::kReal:
      if (b.max == kUnbounded) {
        text = absl::StrCat(limit.min_inclusive ? ">= " : "> ",
                            FormatShortest(b.min), " ", limit.unit);
      } else {
        text = absl::StrCat(limit.min_inclusive ? "[" : "(",
                            FormatShortest(b.min), ", ", FormatShortest(b.max),
                            limit.max_inclusive ? "] " : ") ", limit.unit);
      }
      break;
    case FieldKind::kInteger:
      text = absl::StrCat(FormatShortest(b.min), " .. ", FormatShortest(b.max));
      break;
    case FieldKind::kCount:
      text = absl::StrCat(FormatShortest(b.min), " to ", FormatShortest(b.max),
                          " ", limit.unit);
      break;
    case FieldKind::kEnum:
      text = limit.allowed;
      break;
    case FieldKind::kIndex:
      text = "[0, N) (N = the clip's frame count)";
      break;
  }
  if (limit.note != nullptr) absl::StrAppend(&text, " (", limit.note, ")");
  return text;
}

bool WithinLimit(const FieldLimit& limit, double value,
                 double oculomotor_range_deg) {
  if (!std::isfinite(value)) return false;
  if (limit.zero_means != nullptr && value == 0.0) return true;
  if (limit.kind == FieldKind::kInteger && value != std::floor(value)) {
    return false;
  }
  const Bounds b = BoundsOf(limit, oculomotor_range_deg);
  return (limit.min_inclusive ? value >= b.min : value > b.min) &&
         (limit.max_inclusive ? value <= b.max : value < b.max);
}

absl::Status CheckField(const FieldLimit& limit, absl::string_view path,
                        double value, double oculomotor_range_deg) {
  if (WithinLimit(limit, value, oculomotor_range_deg)) {
    return absl::OkStatus();
  }
  const std::string range = RangeText(limit, oculomotor_range_deg);
  const std::string got = FormatShortest(value);
  std::string message;
  switch (limit.kind) {
    case FieldKind::kCount:
      message = absl::StrCat(path, " must hold ", range, "; got ", got);
      break;
    case FieldKind::kInteger:
      message = limit.zero_means != nullptr
                    ? absl::StrCat(path, " must be 0 (", limit.zero_means,
                                   ") or in ", range, "; got ", got)
                    : absl::StrCat(path, " must be in ", range, "; got ", got);
      break;
    default:
      message =
          limit.zero_means != nullptr
              ? absl::StrCat(path, " must be 0 (", limit.zero_means,
                             ") or a finite number in ", range, "; got ", got)
              : absl::StrCat(path, " must be a finite number in ", range,
                             "; got ", got);
      break;
  }
  return WithField(absl::InvalidArgumentError(message), path);
}

absl::Status EnumFieldError(const FieldLimit& limit, absl::string_view path,
                            int value) {
  return WithField(absl::InvalidArgumentError(absl::StrCat(
                       path, " must be ", limit.allowed, "; got ", value)),
                   path);
}

}  // namespace headeye
