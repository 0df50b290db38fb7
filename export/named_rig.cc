// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0

#include "headeye/export/named_rig.h"

#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <utility>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "headeye/export/rig.h"
#include "headeye/model/numbers.h"
#include "nlohmann/json.hpp"

namespace headeye::exporter {
namespace {

using Json = nlohmann::json;

constexpr RigJointId kAllJoints[] = {
    RigJointId::kNeck,         RigJointId::kHead,
    RigJointId::kLeftEye,      RigJointId::kRightEye,
    RigJointId::kLeftUpperLid, RigJointId::kRightUpperLid,
};

// A rest quaternion's norm may be off 1 by this much (text written with six
// or seven digits); it is then normalized.
constexpr double kUnitTolerance = 1e-6;

// Where the head sits on a neck bone by default: the top of the cervical
// spine is about 10 cm below the head's pivot's usual place in the rigs.
constexpr double kHeadOnNeckM[3] = {0.0, 0.10, 0.0};

std::array<double, 3> Offset(const double (&m)[3]) {
  return {m[0], m[1], m[2]};
}

// The default place of each joint in its parent.
std::array<double, 3> DefaultOffset(RigJointId joint, bool neck) {
  switch (joint) {
    case RigJointId::kNeck:
      return {0.0, 0.0, 0.0};
    case RigJointId::kHead:
      return neck ? Offset(kHeadOnNeckM) : Offset(kHeadPositionM);
    case RigJointId::kLeftEye:
    case RigJointId::kLeftUpperLid:
      return Offset(kLeftEyeOffsetM);
    case RigJointId::kRightEye:
    case RigJointId::kRightUpperLid:
      return Offset(kRightEyeOffsetM);
  }
  return {0.0, 0.0, 0.0};
}

// The parent every joint must have: the neck is the file's root, the head
// hangs from the neck (or is the root), the eyes and lids from the head.
std::string_view RequiredParent(RigJointId joint, bool neck) {
  switch (joint) {
    case RigJointId::kNeck:
      return "";
    case RigJointId::kHead:
      return neck ? "neck" : "";
    default:
      return "head";
  }
}

NamedRig MakeRig(std::string name, const std::array<const char*, 6>& bones,
                 double neck_share) {
  NamedRig rig;
  rig.name = std::move(name);
  rig.neck_share = neck_share;
  const bool neck = bones[0] != nullptr;
  for (RigJointId id : kAllJoints) {
    const char* bone = bones[static_cast<int>(id)];
    if (bone == nullptr) continue;
    RigJoint& joint = rig.joint(id);
    joint.present = true;
    joint.bone = bone;
    joint.offset_m = DefaultOffset(id, neck);
  }
  return rig;
}

absl::Status FieldError(const std::string& path, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat(path, ": ", what));
}

std::string TypeName(const Json& value) { return value.type_name(); }

// Refuses keys of `object` (at `path`) outside `allowed`.
absl::Status CheckKeys(const Json& object, const std::string& path,
                       const std::vector<std::string>& allowed) {
  for (const auto& [key, value] : object.items()) {
    bool known = false;
    for (const std::string& a : allowed) known = known || key == a;
    if (!known) {
      return FieldError(path.empty() ? key : absl::StrCat(path, ".", key),
                        absl::StrCat("unknown field; the fields are ",
                                     absl::StrJoin(allowed, ", ")));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<double> ReadNumber(const Json& value, const std::string& path) {
  if (!value.is_number()) {
    return FieldError(path,
                      absl::StrCat("must be a number; got ", TypeName(value)));
  }
  const double number = value.get<double>();
  if (!std::isfinite(number)) return FieldError(path, "must be finite");
  return number;
}

template <size_t N>
absl::StatusOr<std::array<double, N>> ReadArray(const Json& value,
                                                const std::string& path) {
  if (!value.is_array() || value.size() != N) {
    return FieldError(
        path,
        absl::StrCat("must be an array of ", N, " numbers; got ",
                     value.is_array() ? absl::StrCat(value.size(), " elements")
                                      : TypeName(value)));
  }
  std::array<double, N> out{};
  for (size_t i = 0; i < N; ++i) {
    absl::StatusOr<double> n =
        ReadNumber(value[i], absl::StrCat(path, "[", i, "]"));
    if (!n.ok()) return n.status();
    out[i] = *n;
  }
  return out;
}

absl::Status ReadJoint(const Json& value, const std::string& path,
                       RigJointId id, bool neck, RigJoint* joint) {
  if (!value.is_object()) {
    return FieldError(path,
                      absl::StrCat("must be an object; got ", TypeName(value)));
  }
  if (absl::Status s =
          CheckKeys(value, path, {"bone", "rest", "parent", "offset_m"});
      !s.ok()) {
    return s;
  }
  joint->present = true;
  const auto bone = value.find("bone");
  if (bone == value.end()) return FieldError(path + ".bone", "required");
  if (!bone->is_string() || bone->get<std::string>().empty()) {
    return FieldError(path + ".bone", "must be a non-empty string");
  }
  joint->bone = bone->get<std::string>();
  joint->offset_m = DefaultOffset(id, neck);
  if (const auto rest = value.find("rest"); rest != value.end()) {
    absl::StatusOr<std::array<double, 4>> q =
        ReadArray<4>(*rest, path + ".rest");
    if (!q.ok()) return q.status();
    const double norm = std::sqrt((*q)[0] * (*q)[0] + (*q)[1] * (*q)[1] +
                                  (*q)[2] * (*q)[2] + (*q)[3] * (*q)[3]);
    if (!(std::abs(norm - 1.0) <= kUnitTolerance)) {
      return FieldError(
          path + ".rest",
          absl::StrCat("must be a unit quaternion [x, y, z, w] (norm within ",
                       FormatShortest(kUnitTolerance), " of 1); got norm ",
                       FormatShortest(norm)));
    }
    for (double& c : *q) c /= norm;
    joint->rest = *q;
  }
  if (const auto offset = value.find("offset_m"); offset != value.end()) {
    absl::StatusOr<std::array<double, 3>> m =
        ReadArray<3>(*offset, path + ".offset_m");
    if (!m.ok()) return m.status();
    joint->offset_m = *m;
  }
  const std::string_view want = RequiredParent(id, neck);
  if (const auto parent = value.find("parent"); parent != value.end()) {
    const bool ok =
        want.empty()
            ? parent->is_null() ||
                  (parent->is_string() && parent->get<std::string>().empty())
            : parent->is_string() && parent->get<std::string>() == want;
    if (!ok) {
      return FieldError(
          path + ".parent",
          want.empty()
              ? std::string("must be null or \"\" (this joint is the file's "
                            "root)")
              : absl::StrCat("must be \"", std::string(want), "\""));
    }
  }
  return absl::OkStatus();
}

// Rejects an object that names a key twice, which nlohmann would read as
// the last of them.
absl::StatusOr<Json> ParseStrict(std::string_view text) {
  std::vector<std::set<std::string>> keys;
  std::string duplicate;
  const Json::parser_callback_t callback =
      [&keys, &duplicate](int depth, Json::parse_event_t event,
                          Json& parsed) -> bool {
    (void)depth;
    switch (event) {
      case Json::parse_event_t::object_start:
        keys.emplace_back();
        break;
      case Json::parse_event_t::object_end:
        if (!keys.empty()) keys.pop_back();
        break;
      case Json::parse_event_t::key:
        if (!keys.empty() &&
            !keys.back().insert(parsed.get<std::string>()).second &&
            duplicate.empty()) {
          duplicate = parsed.get<std::string>();
        }
        break;
      default:
        break;
    }
    return true;
  };
  Json json = Json::parse(text.begin(), text.end(), callback,
                          /*allow_exceptions=*/false);
  if (json.is_discarded()) {
    return absl::InvalidArgumentError("(top level): not JSON");
  }
  if (!duplicate.empty()) {
    return FieldError(duplicate, "given twice");
  }
  return json;
}

}  // namespace

std::string_view RigJointKey(RigJointId joint) {
  switch (joint) {
    case RigJointId::kNeck:
      return "neck";
    case RigJointId::kHead:
      return "head";
    case RigJointId::kLeftEye:
      return "leftEye";
    case RigJointId::kRightEye:
      return "rightEye";
    case RigJointId::kLeftUpperLid:
      return "leftUpperLid";
    case RigJointId::kRightUpperLid:
      return "rightUpperLid";
  }
  return "";
}

const std::vector<std::string>& BuiltInRigNames() {
  static const std::vector<std::string>* const kNames =
      new std::vector<std::string>{"headeye", "vrm", "mixamo", "metahuman"};
  return *kNames;
}

absl::StatusOr<NamedRig> BuiltInRig(std::string_view name) {
  if (name == "headeye") {
    return MakeRig("headeye",
                   {nullptr, kHeadJoint, kLeftEyeJoint, kRightEyeJoint,
                    kLeftUpperLidJoint, kRightUpperLidJoint},
                   0.0);
  }
  // VRM 1.0's humanoid bone names; its lids are the blink expression.
  if (name == "vrm") {
    return MakeRig(
        "vrm", {"neck", "head", "leftEye", "rightEye", nullptr, nullptr}, 0.0);
  }
  if (name == "mixamo") {
    return MakeRig("mixamo",
                   {"mixamorig:Neck", "mixamorig:Head", "mixamorig:LeftEye",
                    "mixamorig:RightEye", nullptr, nullptr},
                   0.0);
  }
  if (name == "metahuman") {
    return MakeRig(
        "metahuman",
        {"neck_02", "head", "FACIAL_L_Eye", "FACIAL_R_Eye", nullptr, nullptr},
        0.0);
  }
  return absl::InvalidArgumentError(absl::StrCat(
      "must be one of ", absl::StrJoin(BuiltInRigNames(), ", "),
      " or a rig file ending in .json; got '", std::string(name), "'"));
}

absl::StatusOr<NamedRig> ParseRigFile(std::string_view text) {
  absl::StatusOr<Json> parsed = ParseStrict(text);
  if (!parsed.ok()) return parsed.status();
  const Json& json = *parsed;
  if (!json.is_object()) {
    return FieldError("(top level)", "must be an object");
  }
  if (absl::Status s = CheckKeys(json, "", {"name", "neck_share", "joints"});
      !s.ok()) {
    return s;
  }
  NamedRig rig;
  rig.name = "file";
  if (const auto name = json.find("name"); name != json.end()) {
    if (!name->is_string() || name->get<std::string>().empty()) {
      return FieldError("name", "must be a non-empty string");
    }
    rig.name = name->get<std::string>();
  }
  if (const auto share = json.find("neck_share"); share != json.end()) {
    absl::StatusOr<double> s = ReadNumber(*share, "neck_share");
    if (!s.ok()) return s.status();
    if (!(*s >= 0.0 && *s <= 1.0)) {
      return FieldError("neck_share", absl::StrCat("must be in [0, 1]; got ",
                                                   FormatShortest(*s)));
    }
    rig.neck_share = *s;
  }
  const auto joints = json.find("joints");
  if (joints == json.end()) return FieldError("joints", "required");
  if (!joints->is_object()) return FieldError("joints", "must be an object");
  std::vector<std::string> keys;
  for (RigJointId id : kAllJoints) keys.emplace_back(RigJointKey(id));
  if (absl::Status s = CheckKeys(*joints, "joints", keys); !s.ok()) return s;
  const bool neck = joints->contains("neck");
  for (RigJointId id : kAllJoints) {
    const std::string key(RigJointKey(id));
    const std::string path = absl::StrCat("joints.", key);
    const auto value = joints->find(key);
    if (value == joints->end()) {
      if (id == RigJointId::kHead || id == RigJointId::kLeftEye ||
          id == RigJointId::kRightEye) {
        return FieldError(path, "required (head, leftEye and rightEye are)");
      }
      continue;
    }
    if (absl::Status s = ReadJoint(*value, path, id, neck, &rig.joint(id));
        !s.ok()) {
      return s;
    }
  }
  if (rig.neck_share > 0.0 && !neck) {
    return FieldError("neck_share",
                      "must be 0 without a joints.neck to take it");
  }
  std::set<std::string> bones;
  for (RigJointId id : kAllJoints) {
    const RigJoint& joint = rig.joint(id);
    if (joint.present && !bones.insert(joint.bone).second) {
      return FieldError(
          absl::StrCat("joints.", std::string(RigJointKey(id)), ".bone"),
          absl::StrCat("'", joint.bone, "' names another joint's bone too"));
    }
  }
  return rig;
}

absl::Status CheckBvhNames(const NamedRig& rig) {
  for (RigJointId id : kAllJoints) {
    const RigJoint& joint = rig.joint(id);
    if (!joint.present) continue;
    for (char c : joint.bone) {
      if (std::isspace(static_cast<unsigned char>(c)) || c == '{' || c == '}') {
        return FieldError(
            absl::StrCat("joints.", std::string(RigJointKey(id)), ".bone"),
            absl::StrCat("'", joint.bone,
                         "' has white space or a brace, which a BVH joint "
                         "name cannot hold"));
      }
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<NamedRig> LoadRig(std::string_view name_or_path) {
  auto flag_error = [](const absl::Status& s) {
    return absl::Status(s.code(), absl::StrCat("--rig: ", s.message()));
  };
  if (!absl::EndsWith(std::string(name_or_path), ".json")) {
    absl::StatusOr<NamedRig> rig = BuiltInRig(name_or_path);
    if (!rig.ok()) return flag_error(rig.status());
    return rig;
  }
  const std::string path(name_or_path);
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    return absl::NotFoundError(absl::StrCat("--rig: cannot read ", path));
  }
  const std::string text(std::istreambuf_iterator<char>(file), {});
  absl::StatusOr<NamedRig> rig = ParseRigFile(text);
  if (!rig.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("--rig: ", path, ": ", rig.status().message()));
  }
  return rig;
}

}  // namespace headeye::exporter
