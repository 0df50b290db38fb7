// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// Strict JSON for headeye's messages (gaze scripts, requests). protobuf's
// JsonStringToMessage (3.21) accepts text that is not JSON, or that says a
// field twice, and silently keeps one of the values: a trailing comma,
// single-quoted strings, a key given twice ("fps": 30, "fps": 60) and a
// field given in both of its spellings ("yawDeg": 30, "yaw_deg": -30) all
// parse. A script that says two things must not be read as one of them, so
// StrictJsonToMessage refuses such text first, naming where: line and
// column, and the field path as the contract spells it
// ("targets[2].yaw_deg"), then hands the text to protobuf.

#ifndef HEADEYE_PROTO_STRICT_JSON_H_
#define HEADEYE_PROTO_STRICT_JSON_H_

#include <string_view>

#include "absl/status/status.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"

namespace headeye::wire {

// How deep objects and arrays may nest; deeper text is refused rather than
// recursed into (headeye's messages nest three levels).
inline constexpr int kMaxJsonDepth = 64;

// OK when `json` is one JSON value as RFC 8259 defines it (double-quoted
// strings with valid escapes, no trailing commas, no comments, nothing
// after the value) and, read as a `descriptor` message, no object names a
// key twice or a field by both its proto name and its JSON name (also
// inside nested messages and repeated messages; a map's keys only must be
// distinct). Keys that name no field are left to protobuf, which refuses
// them. Otherwise INVALID_ARGUMENT "LINE:COLUMN: PATH: what" (1-based, the
// column counted in bytes; PATH in proto field names with [k] for an array
// element, e.g. "targets[2].yaw_deg", or "(top level)"), with PATH as the
// kFieldPayloadUrl payload when it names a field.
absl::Status CheckStrictJson(std::string_view json,
                             const google::protobuf::Descriptor& descriptor);

// CheckStrictJson, then protobuf's JsonStringToMessage into `message`
// (cleared first), whose errors come back as INVALID_ARGUMENT with
// protobuf's message.
absl::Status StrictJsonToMessage(std::string_view json,
                                 google::protobuf::Message* message);

}  // namespace headeye::wire

#endif  // HEADEYE_PROTO_STRICT_JSON_H_
