/* Copyright 2026 The headeye Authors.
 * SPDX-License-Identifier: Apache-2.0
 *
 * headeye_c_consumer: a C99 program on the installed C API. It makes the
 * paper's case (55 degrees, 2 s, 60 fps) as a one-target script, evaluates
 * it in two chunks, checks that a bad script is refused naming its field,
 * and prints "frames N gaze_end G"; exits 0 only if all of it held. */

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "headeye/c/headeye.h"

static int Fail(const char* what) {
  fprintf(stderr, "headeye_c_consumer: %s: %s\n", what, headeye_last_error());
  return 1;
}

int main(void) {
  const char* bad = "{\"fps\": 60, \"targets\": [{\"yaw_deg\": 91}]}";
  const char* script =
      "{\"fps\": 60, \"mode\": \"SYNTHESIS_MODE_PAPER\", \"targets\": "
      "[{\"yaw_deg\": 55, \"display_time_s\": 2.0}]}";
  headeye_clip* clip;
  headeye_frame* frames;
  uint32_t n;
  if (headeye_clip_from_json(bad, NULL) != NULL) {
    return Fail("a yaw of 91 was accepted");
  }
  if (strncmp(headeye_last_error(), "targets[0].yaw_deg", 18) != 0) {
    return Fail("the error does not name targets[0].yaw_deg");
  }
  clip = headeye_clip_from_json(script, NULL);
  if (clip == NULL) return Fail("the script was refused");
  n = headeye_clip_frame_count(clip);
  frames = malloc(n * sizeof *frames);
  if (frames == NULL) return Fail("out of memory");
  if (headeye_clip_evaluate(clip, 0, n / 2, frames) != 0 ||
      headeye_clip_evaluate(clip, n / 2, n - n / 2, frames + n / 2) != 0) {
    return Fail("evaluate");
  }
  if (headeye_clip_evaluate(clip, n - 1, 2, frames) != -1) {
    return Fail("frames past the end were served");
  }
  printf("frames %u gaze_end %.2f\n", (unsigned)n, frames[n - 1].gaze_yaw_deg);
  free(frames);
  headeye_clip_free(clip);
  return 0;
}
