/* Copyright 2026 The headeye Authors.
 * SPDX-License-Identifier: Apache-2.0
 *
 * headeye's C API: the gaze-script model behind a C ABI, for engines and
 * languages that cannot link C++ (Unity through bindings/csharp/Headeye.cs,
 * or any FFI). A clip is made once from a GazeScript in proto3 JSON and then
 * evaluated by frame index into a caller's buffer:
 *
 *   headeye_clip* clip = headeye_clip_from_json(script_json, NULL);
 *   if (clip == NULL) { fprintf(stderr, "%s\n", headeye_last_error()); ... }
 *   uint32_t n = headeye_clip_frame_count(clip);
 *   headeye_frame* frames = malloc(n * sizeof(headeye_frame));
 *   if (headeye_clip_evaluate(clip, 0, n, frames) != 0) { ... }
 *   headeye_clip_free(clip);
 *
 * Nothing throws or aborts across this interface: every argument is checked,
 * and a failing call returns NULL or -1 and leaves a message for
 * headeye_last_error(). The frames are those of the C++ headeye::Clip (and
 * of `headeye script FILE --local`) bit for bit.
 *
 * Threads: a clip is immutable once made, so any number of threads may
 * evaluate one clip at once; headeye_clip_free must not race with them.
 * Errors are per thread. */

#ifndef HEADEYE_C_HEADEYE_H_
#define HEADEYE_C_HEADEYE_H_

#include <stdint.h>

#if defined(_WIN32)
#if defined(HEADEYE_C_BUILDING)
#define HEADEYE_C_API __declspec(dllexport)
#else
#define HEADEYE_C_API __declspec(dllimport)
#endif
#else
#define HEADEYE_C_API __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* A planned gaze script. Opaque: made by headeye_clip_from_json, released
 * by headeye_clip_free. */
typedef struct headeye_clip headeye_clip;

/* One frame: every field of headeye.v1.HeadEyeFrame, with its name and
 * units. Angles are degrees, yaw + to the character's left, pitch + up;
 * head angles relative to the head's initial facing (the body), eye angles
 * relative to the head. 152 bytes with natural alignment (the C# binding
 * declares the same layout). */
typedef struct headeye_frame {
  uint32_t index;      /* 0-based frame number, [0, N). */
  double time_s;       /* index / fps, seconds from the clip's start. */
  double head_yaw_deg; /* Head relative to the body. */
  double eye_yaw_deg;  /* Eye relative to the head. */
  double gaze_yaw_deg; /* head_yaw_deg + eye_yaw_deg. */
  /* headeye.v1.EyePhase: 1 LATENCY, 2 SACCADE, 3 VOR, 4 FIXATION. */
  int32_t eye_phase;
  /* headeye.v1.HeadPhase: 1 LATENCY, 2 MOVEMENT, 3 HOLD. */
  int32_t head_phase;
  double head_pitch_deg; /* Head relative to the body. */
  double eye_pitch_deg;  /* Eye relative to the head. */
  double gaze_pitch_deg; /* head_pitch_deg + eye_pitch_deg. */
  /* Blink closure of the upper lids, [0, 1]: 0 open, 1 closed; 0 in every
   * frame when the script's blinks is false. */
  double eyelid_closure;
  /* The script target this frame's shift is going to, [0, targets); 0
   * before the first onset. */
  uint32_t target_index;
  /* Each eye relative to the head, degrees, signed as eye_yaw_deg and
   * eye_pitch_deg (which are their means); equal to them for targets at
   * infinity, apart for near points (vergence). */
  double left_eye_yaw_deg;
  double right_eye_yaw_deg;
  double left_eye_pitch_deg;
  double right_eye_pitch_deg;
  /* The current target's direction in the body frame seen from the eye
   * midpoint (degrees, 0 before the first onset), the distance from the eye
   * midpoint to it (metres, 0 = at infinity) and the upper lids'
   * gaze-following rotation (degrees, + up; 0 unless the script's
   * life.lids_follow_gaze; eyelid_closure stays the blink). */
  double target_yaw_deg;
  double target_pitch_deg;
  double fixation_distance_m;
  double upper_lid_deg;
} headeye_frame;

/* A clip from `script_json`, a headeye.v1.GazeScript in proto3 JSON (UTF-8,
 * NUL-terminated; field names in either spelling, unknown fields are
 * errors), planned against the model in `model_json`: a headeye.v1.ModelFile
 * in proto3 JSON (models/paper.json is the built-in one), or NULL for the
 * built-in paper model. The script's start_frame and frames_per_chunk are
 * transport settings and are not used (frames_per_chunk is still checked,
 * as the server does); its model, when set, must be the name of the model
 * given ("paper" for NULL).
 *
 * NULL on error, and headeye_last_error() says why, the field path first:
 * "targets[0].yaw_deg must be a finite number in [-90, 90] degrees; got
 * 100", "script_json: NULL", "model_json: rows[2].eye_latency.slope: ...".
 * Costs O(K log K) time and O(K) memory for K targets, not the clip's
 * length. */
HEADEYE_C_API headeye_clip* headeye_clip_from_json(const char* script_json,
                                                   const char* model_json);

/* This thread's last error, "" when the thread's last headeye_* call
 * succeeded (every call but headeye_last_error sets or clears it). UTF-8,
 * valid until this thread's next headeye_* call; never NULL. */
HEADEYE_C_API const char* headeye_last_error(void);

/* The clip's frame count N = ceil(end_time_s * fps - 1e-9) + 1, in
 * [1, 3600000]; 0 (and the error "clip: NULL") for a NULL clip. */
HEADEYE_C_API uint32_t headeye_clip_frame_count(const headeye_clip* clip);

/* Frames first .. first + count - 1 into out[0 .. count - 1]; each frame is
 * a pure function of its index, so any chunking gives the same bits. No
 * allocation, O(count log K) for K targets.
 * 0 on success (count 0 writes nothing, allows out NULL, and needs only
 * first <= N), else -1 and the last error names the argument: "clip: NULL",
 * "out: NULL", "first: ..." when first >= N, "count: ..." when
 * first + count > N (computed without overflow, so any count is safe).
 * out is not written on error. */
HEADEYE_C_API int headeye_clip_evaluate(const headeye_clip* clip,
                                        uint32_t first, uint32_t count,
                                        headeye_frame* out);

/* Releases `clip`; NULL is a no-op. */
HEADEYE_C_API void headeye_clip_free(headeye_clip* clip);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* HEADEYE_C_HEADEYE_H_ */
