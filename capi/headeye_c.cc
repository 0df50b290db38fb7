// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The C API (headeye/c/headeye.h) over headeye::Clip. The script goes the
// CLI's way, proto3 JSON -> headeye.v1.GazeScript -> wire::ScriptFromProto,
// so both read a script the same; the model file goes through
// ParseModelFile. Every entry point catches what the C++ below it may throw
// (allocation failure is the only exception the model and protobuf raise)
// and turns it into an error: nothing unwinds into a C caller.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <new>
#include <string>
#include <utility>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "google/protobuf/util/json_util.h"
#include "headeye/c/headeye.h"
#include "headeye/model/clip.h"
#include "headeye/model/frame.h"
#include "headeye/model/request.h"
#include "headeye/model/script.h"
#include "headeye/model/tables.h"
#include "headeye/v1/headeye.pb.h"
#include "proto/frame_encoder.h"
#include "proto/model_file.h"
#include "proto/strict_json.h"
#include "proto/wire.h"

struct headeye_clip {
  explicit headeye_clip(headeye::Clip c) : clip(std::move(c)) {}
  headeye::Clip clip;
};

namespace headeye::c_api {
namespace {

// The frame layout the header promises and the C# binding declares.
static_assert(sizeof(headeye_frame) == 152, "headeye_frame layout changed");
static_assert(offsetof(headeye_frame, time_s) == 8);
static_assert(offsetof(headeye_frame, eye_phase) == 40);
static_assert(offsetof(headeye_frame, head_pitch_deg) == 48);
static_assert(offsetof(headeye_frame, target_index) == 80);
static_assert(offsetof(headeye_frame, left_eye_yaw_deg) == 88);
static_assert(offsetof(headeye_frame, upper_lid_deg) == 144);

thread_local std::string last_error;

// Sets this thread's error; never throws (a message that cannot be
// allocated is replaced by a fixed one that fits in any string's buffer).
void SetError(const std::string& message) noexcept {
  try {
    last_error = message;
  } catch (...) {
    last_error.clear();
  }
}
void ClearError() noexcept { last_error.clear(); }

// "<path>: <what> (line:column)" for a strict-JSON refusal that names a
// field, "script_json: not JSON: <line:column>: <what>" otherwise.
std::string StrictJsonError(const absl::Status& status) {
  const std::string message(status.message());
  const auto path = status.GetPayload(kFieldPayloadUrl);
  // The message is "LINE:COLUMN: PATH: what".
  const size_t place_end = message.find(": ");
  const std::string place =
      place_end == std::string::npos ? "" : message.substr(0, place_end);
  if (path.has_value() && place_end != std::string::npos) {
    const std::string field(*path);
    const std::string prefix = absl::StrCat(place, ": ", field, ": ");
    if (absl::StartsWith(message, prefix)) {
      return absl::StrCat(field, ": ", message.substr(prefix.size()), " (",
                          place, ")");
    }
  }
  return absl::StrCat("script_json: not JSON: ", message);
}

// "<path>: <what>" for protobuf's JSON parse errors, which spell a field's
// path "(targets[0].yaw_deg): ..." or, for an unknown field, "... name:
// Cannot find field."; syntax errors name no field.
std::string JsonParseError(const std::string& message) {
  std::string parent;
  size_t rest = 0;
  if (!message.empty() && message[0] == '(') {
    const size_t close = message.find(')');
    if (close != std::string::npos) {
      parent = message.substr(1, close - 1);
      rest = close + 1;
      if (rest < message.size() && message[rest] == ':') ++rest;
      while (rest < message.size() && message[rest] == ' ') ++rest;
    }
  }
  static constexpr char kUnknown[] = ": Cannot find field.";
  const size_t unknown = message.find(kUnknown, rest);
  if (unknown != std::string::npos &&
      message.find_first_of(" :", rest) == unknown) {
    const std::string name = message.substr(rest, unknown - rest);
    return absl::StrCat(parent.empty() ? name : absl::StrCat(parent, ".", name),
                        ": unknown field of headeye.v1.GazeScript");
  }
  if (!parent.empty()) {
    return absl::StrCat(parent, ": ", message.substr(rest));
  }
  // Protobuf follows a syntax error with the text around it on further
  // lines; the first line says what is wrong.
  return absl::StrCat(
      "script_json: not a headeye.v1.GazeScript in proto3 JSON: ",
      message.substr(0, message.find('\n')));
}

// The model's validation message with its field path first (the model's
// messages start with it already; this keeps that true for any that do not).
std::string ScriptError(const absl::Status& status) {
  const std::string field = InvalidField(status);
  const std::string message(status.message());
  if (field.empty() || absl::StartsWith(message, field)) return message;
  return absl::StrCat(field, ": ", message);
}

void ToC(const Frame& f, headeye_frame* out) {
  out->index = f.index;
  out->time_s = f.time_s;
  out->head_yaw_deg = f.head_yaw_deg;
  out->eye_yaw_deg = f.eye_yaw_deg;
  out->gaze_yaw_deg = f.gaze_yaw_deg;
  // The proto's enum numbers, as the contract says.
  out->eye_phase = wire::EyePhaseToProto(f.eye_phase);
  out->head_phase = wire::HeadPhaseToProto(f.head_phase);
  out->head_pitch_deg = f.head_pitch_deg;
  out->eye_pitch_deg = f.eye_pitch_deg;
  out->gaze_pitch_deg = f.gaze_pitch_deg;
  out->eyelid_closure = f.eyelid_closure;
  out->target_index = f.target_index;
  out->left_eye_yaw_deg = f.left_eye_yaw_deg;
  out->right_eye_yaw_deg = f.right_eye_yaw_deg;
  out->left_eye_pitch_deg = f.left_eye_pitch_deg;
  out->right_eye_pitch_deg = f.right_eye_pitch_deg;
  out->target_yaw_deg = f.target_yaw_deg;
  out->target_pitch_deg = f.target_pitch_deg;
  out->fixation_distance_m = f.fixation_distance_m;
  out->upper_lid_deg = f.upper_lid_deg;
}

// The clip `script_json` asks for, or an error message for the caller.
absl::StatusOr<Clip> MakeClip(const char* script_json, const char* model_json) {
  if (script_json == nullptr) {
    return absl::InvalidArgumentError(
        "script_json: NULL; expected a headeye.v1.GazeScript in proto3 JSON");
  }
  ModelTables tables = DefaultModelTables();
  std::string model_name = wire::kBuiltinModelName;
  if (model_json != nullptr) {
    absl::StatusOr<LoadedModel> loaded =
        ParseModelFile(model_json, "model_json");
    if (!loaded.ok()) return loaded.status();
    tables = std::move(loaded->tables);
    model_name = loaded->name;
  }
  v1::GazeScript proto;
  // Text protobuf would read as one of two things it says (a key twice, a
  // field in both spellings, a trailing comma) is refused first, as the CLI
  // refuses it.
  if (const absl::Status strict =
          wire::CheckStrictJson(script_json, *proto.GetDescriptor());
      !strict.ok()) {
    return absl::InvalidArgumentError(StrictJsonError(strict));
  }
  if (const auto parsed =
          google::protobuf::util::JsonStringToMessage(script_json, &proto);
      !parsed.ok()) {
    return absl::InvalidArgumentError(
        JsonParseError(std::string(parsed.message())));
  }
  absl::StatusOr<GazeScript> script = wire::ScriptFromProto(proto, tables);
  if (!script.ok()) {
    return absl::InvalidArgumentError(ScriptError(script.status()));
  }
  // A script that names a model must get that model, not another one that
  // happens to be passed (or the built-in one) in its place.
  if (!proto.model().empty() && proto.model() != model_name) {
    return absl::InvalidArgumentError(absl::StrCat(
        wire::kModelField, ": the script asks for model \"", proto.model(),
        "\" but ",
        model_json == nullptr
            ? absl::StrCat("model_json is NULL (the built-in model \"",
                           wire::kBuiltinModelName, "\")")
            : absl::StrCat("model_json is the model \"", model_name, "\""),
        "; leave the script's model empty or make them agree"));
  }
  absl::StatusOr<Clip> clip = Clip::Make(*script, tables);
  if (!clip.ok()) {
    return absl::InvalidArgumentError(ScriptError(clip.status()));
  }
  return clip;
}

// Frames converted per pass: the model's frames go through a buffer on the
// stack, so evaluation allocates nothing whatever `count` is.
constexpr uint32_t kChunkFrames = 128;

}  // namespace
}  // namespace headeye::c_api

extern "C" {

headeye_clip* headeye_clip_from_json(const char* script_json,
                                     const char* model_json) {
  using headeye::c_api::SetError;
  try {
    absl::StatusOr<headeye::Clip> clip =
        headeye::c_api::MakeClip(script_json, model_json);
    if (!clip.ok()) {
      SetError(std::string(clip.status().message()));
      return nullptr;
    }
    headeye_clip* out = new headeye_clip(*std::move(clip));
    headeye::c_api::ClearError();
    return out;
  } catch (const std::bad_alloc&) {
    SetError("out of memory while making the clip");
  } catch (const std::exception& e) {
    SetError(absl::StrCat("internal error while making the clip: ", e.what()));
  } catch (...) {
    SetError("internal error while making the clip");
  }
  return nullptr;
}

const char* headeye_last_error(void) {
  return headeye::c_api::last_error.c_str();
}

uint32_t headeye_clip_frame_count(const headeye_clip* clip) {
  if (clip == nullptr) {
    headeye::c_api::SetError("clip: NULL");
    return 0;
  }
  headeye::c_api::ClearError();
  return clip->clip.frame_count();
}

int headeye_clip_evaluate(const headeye_clip* clip, uint32_t first,
                          uint32_t count, headeye_frame* out) {
  using headeye::c_api::SetError;
  if (clip == nullptr) {
    SetError("clip: NULL");
    return -1;
  }
  const uint32_t n = clip->clip.frame_count();
  if (count == 0) {
    if (first > n) {
      SetError(absl::StrCat("first: ", first, " is past the clip's ", n,
                            " frames; expected [0, ", n, "]"));
      return -1;
    }
    headeye::c_api::ClearError();
    return 0;
  }
  if (out == nullptr) {
    SetError("out: NULL; expected room for count frames");
    return -1;
  }
  if (first >= n) {
    SetError(absl::StrCat("first: ", first, " is past the clip's last frame ",
                          n - 1, "; expected [0, ", n, ")"));
    return -1;
  }
  // 64 bits: first + count cannot wrap.
  if (static_cast<uint64_t>(first) + count > n) {
    SetError(absl::StrCat("count: frames ", first, " .. ",
                          static_cast<uint64_t>(first) + count - 1,
                          " run past the clip's ", n,
                          " frames; expected count <= ", n - first));
    return -1;
  }
  headeye::Frame buffer[headeye::c_api::kChunkFrames];
  for (uint32_t done = 0; done < count;) {
    const uint32_t chunk = count - done < headeye::c_api::kChunkFrames
                               ? count - done
                               : headeye::c_api::kChunkFrames;
    clip->clip.Evaluate(first + done, absl::MakeSpan(buffer, chunk));
    for (uint32_t i = 0; i < chunk; ++i) {
      headeye::c_api::ToC(buffer[i], &out[done + i]);
    }
    done += chunk;
  }
  headeye::c_api::ClearError();
  return 0;
}

void headeye_clip_free(headeye_clip* clip) {
  delete clip;
  headeye::c_api::ClearError();
}

}  // extern "C"
