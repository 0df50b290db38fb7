#!/usr/bin/env python3
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
#
# Writes the seed corpora of the script, model-file and recordings fuzzers
# (fuzz/corpus/{script,model_file,recordings}/) from the contract's edge
# cases, so that they can be reviewed and regenerated. GazeScript bytes are
# encoded by hand (proto3 wire format: tags, varints, little-endian doubles)
# so that NaN payloads, -0, unknown fields and truncated messages are exact;
# no protobuf module is needed. Regression inputs found by the fuzzers
# (regression_*) are committed as found and not written here.
#
#   python3 fuzz/make_seeds.py        # from the repository's root

import json
import math
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CORPUS = os.path.join(ROOT, "fuzz", "corpus")


def write(corpus, name, data):
    path = os.path.join(CORPUS, corpus, name)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open(path, "wb") as f:
        f.write(data)


# --- proto3 wire format ------------------------------------------------------


def varint(n):
    n &= (1 << 64) - 1  # Negative enums are 10-byte two's complement.
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def tag(field, wire_type):
    return varint(field << 3 | wire_type)


def f_double(field, value):
    return tag(field, 1) + struct.pack("<d", value)


def f_double_bits(field, bits):
    return tag(field, 1) + struct.pack("<Q", bits)


def f_varint(field, value):
    return tag(field, 0) + varint(value)


def f_bytes(field, data):
    if isinstance(data, str):
        data = data.encode("utf-8")
    return tag(field, 2) + varint(len(data)) + data


def target(onset=0.0, yaw=0.0, pitch=0.0, display=0.0):
    return f_bytes(
        1,
        f_double(1, onset) + f_double(2, yaw) + f_double(3, pitch) +
        f_double(4, display))


def pose(head_yaw=0.0, head_pitch=0.0, eye_yaw=0.0, eye_pitch=0.0):
    return f_bytes(
        2,
        f_double(1, head_yaw) + f_double(2, head_pitch) +
        f_double(3, eye_yaw) + f_double(4, eye_pitch))


MODES = {"unspecified": 0, "gaze_locked": 1, "paper": 2, "natural": 3}


def script(targets, start=None, fps=60.0, mode=1, end_time_s=None,
           start_frame=None, model=None, blinks=None, seed=None,
           frames_per_chunk=None, extra=b""):
    out = b"".join(target(*t) for t in targets)
    if start is not None:
        out += pose(*start)
    if fps is not None:
        out += f_double(3, fps)
    if mode is not None:
        out += f_varint(4, mode)
    if end_time_s is not None:
        out += f_double(5, end_time_s)
    if start_frame is not None:
        out += f_varint(6, start_frame)
    if model is not None:
        out += f_bytes(7, model)
    if blinks is not None:
        out += f_varint(8, 1 if blinks else 0)
    if seed is not None:
        out += f_varint(9, seed)
    if frames_per_chunk is not None:
        out += f_varint(10, frames_per_chunk)
    return out + extra


def next_up(x):
    return math.nextafter(x, math.inf)


def script_seeds():
    s = lambda name, data: write("script", name, data)
    one = [(0.0, 55.0, 0.0, 2.0)]
    for name, mode in MODES.items():
        s(f"one_target_{name}", script(one, mode=mode))
        s(f"oblique_{name}", script([(0.0, 30.0, 20.0, 1.0)], mode=mode))
        s(f"retarget_mid_saccade_{name}",
          script([(0.0, 60.0, 0.0, 0.0), (0.1, -40.0, 15.0, 0.0)],
                 mode=mode, blinks=True, seed=3))
        s(f"start_at_omr_edge_{name}",
          script([(0.2, -70.0, -30.0, 0.5), (1.0, 80.0, 50.0, 0.0)],
                 start=(30.0, 10.0, 50.0, 0.0), mode=mode, blinks=True))
    for mode in (99, 4, -1):
        s(f"mode_{mode if mode >= 0 else 'negative'}", script(one, mode=mode))
    # Many targets: the fuzzer's cap of 48, alternating sides and
    # elevations, at a low frame rate and with blinks so that a run of
    # frames crosses many shifts and fixation windows.
    many = [(0.35 * k, (-1) ** k * (10 + 2 * k % 80), (k % 7 - 3) * 9.0,
             0.0 if k % 3 else 0.75) for k in range(48)]
    s("many_targets_natural", script(many, mode=3, blinks=True, seed=42))
    s("many_targets_paper", script(many, mode=2, fps=29.97))
    s("many_targets_low_fps_blinks",
      script([(4.0 * k, (-1) ** k * 30.0, 0.0, 0.0) for k in range(30)],
             fps=0.5, mode=1, blinks=True, seed=2**64 - 1))
    s("targets_none", script([], fps=60.0))
    # Onsets: equal, decreasing, negative, NaN, infinite, far away.
    s("onsets_equal", script([(1.0, 10.0, 0.0, 0.0), (1.0, 20.0, 0.0, 0.0)]))
    s("onsets_decreasing",
      script([(2.0, 10.0, 0.0, 0.0), (1.0, 20.0, 0.0, 0.0)]))
    s("onset_negative", script([(-1e-300, 10.0, 0.0, 0.0)]))
    s("onset_nan", script([(math.nan, 10.0, 0.0, 0.0)]))
    s("onset_inf", script([(math.inf, 10.0, 0.0, 0.0)]))
    s("onset_after_end_time",
      script([(0.0, 10.0, 0.0, 0.0), (1e300, 20.0, 0.0, 0.0)], end_time_s=3.0))
    s("onset_far_implied_frame_cap",
      script([(0.0, 10.0, 0.0, 0.0), (3599.0, 20.0, 0.0, 0.0)], fps=1000.0))
    # Yaw, pitch and display time at, and just past, their limits.
    for name, value in (("90", 90.0), ("minus_90", -90.0),
                        ("just_over_90", next_up(90.0)), ("nan", math.nan),
                        ("inf", math.inf)):
        s(f"yaw_{name}", script([(0.0, value, 0.0, 0.0)]))
    for name, value in (("60", 60.0), ("minus_60", -60.0),
                        ("just_over_60", next_up(60.0)),
                        ("minus_zero", -0.0), ("nan", math.nan)):
        s(f"pitch_{name}", script([(0.0, 20.0, value, 0.0)], mode=3))
    for name, value in (("0", 0.0), ("60", 60.0), ("over_60", next_up(60.0)),
                        ("negative", -0.5), ("tiny", 5e-324)):
        s(f"display_time_{name}", script([(0.0, 20.0, 0.0, value)]))
    # The start pose: head limits, eye on the ellipse's axes, on its edge,
    # inside both semi-axes but outside the ellipse, NaN.
    s("start_head_limits", script(one, start=(90.0, -60.0, 0.0, 0.0)))
    s("start_head_yaw_over", script(one, start=(next_up(90.0), 0, 0, 0)))
    s("start_head_pitch_over", script(one, start=(0, -next_up(60.0), 0, 0)))
    s("start_eye_yaw_omr", script(one, start=(0.0, 0.0, -50.0, 0.0), mode=3))
    s("start_eye_pitch_omr", script(one, start=(0.0, 0.0, 0.0, 40.0), mode=3))
    s("start_eye_yaw_over", script(one, start=(0, 0, next_up(50.0), 0)))
    s("start_eye_pitch_over", script(one, start=(0, 0, 0, next_up(40.0))))
    angle = math.radians(35.0)
    s("start_eye_on_ellipse",
      script(one, start=(0.0, 0.0, 50.0 * math.cos(angle),
                         40.0 * math.sin(angle)), mode=1))
    s("start_eye_outside_ellipse", script(one, start=(0, 0, 40.0, 30.0)))
    s("start_eye_nan", script(one, start=(0, 0, math.nan, 0)))
    # fps and end_time_s, with the frame cap N <= 3,600,001.
    for name, value in (("1000", 1000.0), ("29_97", 29.97), ("tiny", 1e-3),
                        ("subnormal", 5e-324), ("zero", 0.0),
                        ("over_1000", next_up(1000.0)), ("nan", math.nan),
                        ("minus_inf", -math.inf)):
        s(f"fps_{name}", script(one, fps=value))
    s("fps_unset", script(one, fps=None))
    s("end_time_3600_at_1000_fps_over_cap",
      script(one, fps=1000.0, end_time_s=3600.0))
    s("end_time_3599_999_at_1000_fps",
      script(one, fps=1000.0, end_time_s=3599.999, start_frame=3599999))
    s("end_time_before_shift_ends", script(one, end_time_s=0.05))
    s("end_time_negative", script(one, end_time_s=-1.0))
    s("end_time_over_3600", script(one, fps=1.0, end_time_s=next_up(3600.0)))
    s("end_time_nan", script(one, end_time_s=math.nan))
    # start_frame: 0, the last frame, N and the largest uint32 (N = 151 for
    # 55 degrees shown for 2 s at 60 fps: t_end = 2.5 s).
    for name, value in (("last", 150), ("n", 151), ("max", 2**32 - 1),
                        ("mid", 75)):
        s(f"start_frame_{name}", script(one, start_frame=value))
    # frames_per_chunk: the server's default, 1, the largest, one over.
    for name, value in (("1", 1), ("7", 7), ("4096", 4096), ("4097", 4097)):
        s(f"frames_per_chunk_{name}",
          script([(0.0, 30.0, 10.0, 0.0), (0.4, -30.0, -10.0, 0.0)],
                 frames_per_chunk=value, start_frame=3))
    # Blinks on and off, seeds at both ends.
    s("blinks_off", script(one, blinks=False))
    s("blinks_seed_0", script(many[:6], blinks=True, seed=0, mode=3))
    s("blinks_seed_max", script(many[:6], blinks=True, seed=2**64 - 1))
    s("model_named", script(one, model="paper"))
    # Wire oddities: an unknown field, a NaN with a payload, fields out of
    # order, a double with the wrong wire type, truncated bytes, empty.
    s("unknown_field", script(one, extra=f_varint(99, 7) + f_bytes(100, "x")))
    s("nan_payload",
      b"".join([f_bytes(1, f_double(1, 0.0) +
                        f_double_bits(2, 0x7FF8DEADBEEF0001))]) +
      f_double(3, 60.0))
    s("fields_reversed", f_varint(4, 3) + f_double(3, 60.0) + target(
        0.0, 20.0, 5.0, 0.0))
    s("fps_as_varint", script(one, fps=None) + f_varint(3, 60))
    full = script(many[:3], start=(5.0, -5.0, 2.0, 1.0), mode=3, blinks=True,
                  seed=9, frames_per_chunk=16, end_time_s=4.0)
    s("truncated_double", full[:-3])
    s("truncated_target", full[:17])
    s("empty", b"")


# --- model files -------------------------------------------------------------


def model_file_seeds():
    s = lambda name, data: write("model_file", name, data)
    with open(os.path.join(ROOT, "models", "paper.json")) as f:
        paper_text = f.read()
    s("paper.json", paper_text)
    with open(os.path.join(ROOT, "deploy", "k8s", "models", "studio.json")) as f:
        s("studio.json", f.read())
    paper = json.loads(paper_text)

    def variant(name, change):
        m = json.loads(paper_text)
        change(m)
        s(name, json.dumps(m, indent=1) + "\n")

    s("paper_minified.json", json.dumps(paper, separators=(",", ":")))
    s("paper_bom.json", "\ufeff" + paper_text)
    s("paper_crlf.json", paper_text.replace("\n", "\r\n"))
    # Missing fields.
    variant("missing_format_version.json", lambda m: m.pop("format_version"))
    variant("missing_rows.json", lambda m: m.pop("rows"))
    variant("rows_empty.json", lambda m: m.update(rows=[]))
    variant("missing_line.json", lambda m: m["rows"][1].pop("eye_latency"))
    variant("missing_slope.json",
            lambda m: m["rows"][2]["eye_latency"].pop("slope"))
    variant("missing_shape.json", lambda m: m.pop("eye_vor_shape"))
    variant("missing_table_fps.json", lambda m: m.pop("table_fps"))
    variant("missing_omr.json", lambda m: m.pop("oculomotor_range_deg"))
    variant("missing_provenance.json", lambda m: m.pop("provenance"))
    # Extra (unknown) fields, at the top and inside a row.
    variant("extra_top_field.json", lambda m: m.update(comment="hi"))
    variant("extra_row_field.json",
            lambda m: m["rows"][0]["eye_latency"].update(slopee=1))
    # Wrong types.
    variant("wrong_type_fps_string.json", lambda m: m.update(table_fps="thirty"))
    variant("number_as_string.json", lambda m: m.update(table_fps="30"))
    variant("wrong_type_rows_object.json", lambda m: m.update(rows={}))
    variant("wrong_type_slope_bool.json",
            lambda m: m["rows"][0]["eye_latency"].update(slope=True))
    variant("wrong_type_version_float.json",
            lambda m: m.update(format_version=1.5))
    variant("wrong_type_name_number.json", lambda m: m.update(name=7))
    # Values against the rules of ValidateModelTables.
    variant("format_version_2.json", lambda m: m.update(format_version=2))
    variant("slope_nan.json",
            lambda m: m["rows"][0]["eye_vor_angle"].update(intercept="NaN"))
    variant("slope_infinity.json",
            lambda m: m["rows"][0]["eye_vor_angle"].update(slope="-Infinity"))
    variant("display_times_equal.json",
            lambda m: m["rows"][2].update(display_time_s=1))
    variant("display_time_zero.json",
            lambda m: m["rows"][0].update(display_time_s=0))
    variant("shape_b_zero.json", lambda m: m["eye_vor_shape"].update(b=0))
    variant("table_fps_zero.json", lambda m: m.update(table_fps=0))
    variant("omr_negative.json", lambda m: m.update(oculomotor_range_deg=-50))
    # Valid but extreme: a tiny table_fps makes every duration enormous
    # (MakeGazePlan's frame-count refusal, and scripts'); a huge angle
    # overflows PAPER's pose; a tiny OMR; one row only.
    variant("table_fps_tiny.json", lambda m: m.update(table_fps=1e-300))
    variant("table_fps_1e-3.json", lambda m: m.update(table_fps=1e-3))
    variant("angle_huge.json",
            lambda m: m["rows"][0]["eye_saccade_angle"].update(slope=1e308))
    variant("omr_tiny.json", lambda m: m.update(oculomotor_range_deg=1e-9))
    variant("one_row.json", lambda m: m.update(rows=m["rows"][:1]))
    variant("negative_zero.json",
            lambda m: m["rows"][0]["eye_latency"].update(slope=-0.0))
    # lowerCamelCase names (proto3 JSON accepts them too).
    s("camel_case.json",
      paper_text.replace('"format_version"', '"formatVersion"')
      .replace('"table_fps"', '"tableFps"'))
    # Not a model file.
    s("truncated.json", paper_text[:len(paper_text) // 2])
    s("empty.json", "")
    s("null.json", "null")
    s("array.json", "[]")
    s("nested.json", "[" * 200 + "]" * 200)
    s("duplicate_key.json",
      paper_text.replace('"table_fps": 30', '"table_fps": 30, "table_fps": 31'))
    s("invalid_utf8_name.json",
      paper_text.encode().replace(b'"name": "paper"', b'"name": "pa\xffer"'))


# --- recordings --------------------------------------------------------------

TRIALS = ("trial,subject,set,angle_deg,display_time_s\n"
          "t1,alice,1,30,0.5\n"
          "t2,alice,1,-40,1\n")
EYE = ("trial,time_s,x_px,valid\n"
       "t1,-0.01,0,1\n"
       "t1,0.01,1.5,1\n"
       "t2,0,0,1\n")
HEAD_HEADER = ("trial,time_s,fr_x,fr_y,fr_z,fl_x,fl_y,fl_z,br_x,br_y,br_z,"
               "bl_x,bl_y,bl_z\n")
HEAD_ROWS = [
    "t1,0,-0.07,1.7,0.08,0.07,1.7,0.08,-0.06,1.66,-0.1,0.06,1.66,-0.1\n",
    "t1,0.01,-0.07,1.7,0.08,0.07,1.7,0.08,-0.06,1.66,-0.1,0.06,1.66,-0.1\n",
    "t2,0.5,-0.05,1.7,0.09,0.08,1.7,0.07,-0.07,1.66,-0.09,0.05,1.66,-0.11\n",
]
HEAD = HEAD_HEADER + "".join(HEAD_ROWS)


def recordings(trials=TRIALS, eye=EYE, head=HEAD):
    """The fuzzer's input: the three files separated by NUL bytes."""
    return (trials + "\0" + eye + "\0" + head).encode("utf-8")


def recordings_seeds():
    s = lambda name, data: write("recordings", name, data)
    s("basic", recordings())
    # What valid files may look like: comments, blank lines, BOM, CRLF,
    # quoting, surrounding blanks, extra and reordered columns, interleaved
    # trials, invalid eye samples with junk x_px, '+' and exponents.
    s("comments_and_blank_lines", recordings(
        trials="# exported by a tool\n\n   # units: SI\n" + TRIALS + "\n\n",
        eye="\n#c\n" + EYE))
    s("bom_and_crlf", recordings(trials="\ufeff" + TRIALS.replace("\n", "\r\n"),
                                 eye=EYE.replace("\n", "\r\n")))
    s("quoted_fields", recordings(
        trials=('trial,subject,set,angle_deg,display_time_s\n'
                '"t,1","Bob ""B"" Smith",1,"30", 0.5 \n'
                '" #t2",\t eve\t,-2,-40,1\n'),
        eye=('trial,time_s,x_px,valid\n'
             '"t,1",0,1,1\n'
             '" #t2",0,2,"1"\n'),
        head=HEAD_HEADER))
    s("columns_reordered_and_extra", recordings(
        trials=("display_time_s,note,angle_deg,set,subject,trial\n"
                "0.5,x,30,1,alice,t1\n1,y,-40,1,alice,t2\n"),
        eye="valid,x_px,time_s,trial,extra\n1,0,-0.01,t1,a\n1,2,0,t2,b\n"))
    s("interleaved_trials", recordings(
        eye=("trial,time_s,x_px,valid\n"
             "t1,0,0,1\nt2,0,0,1\nt1,0.1,3,1\nt2,0.05,-1,1\n"),
        head=HEAD_HEADER + HEAD_ROWS[0] + HEAD_ROWS[2] + HEAD_ROWS[1]))
    s("invalid_samples", recordings(
        eye=("trial,time_s,x_px,valid\n"
             "t1,0,garbage,0\nt1,0.1,,0\nt1,0.2,5,1\n")))
    s("numbers_with_plus_and_exponents", recordings(
        trials=("trial,subject,set,angle_deg,display_time_s\n"
                "t1,a,+4,+9e1,2e-3\nt2,a,-9223372036854775808,-90,1E+0\n"),
        eye="trial,time_s,x_px,valid\nt1,-1e-300,-0,1\nt1,+0,1.7976931348623157e308,1\n"))
    s("trial_without_samples", recordings(eye="trial,time_s,x_px,valid\n",
                                          head=HEAD_HEADER))
    s("unicode_ids", recordings(
        trials="trial,subject,set,angle_deg,display_time_s\nβ-1,José,1,10,1\n",
        eye="trial,time_s,x_px,valid\nβ-1,0,0,1\n", head=HEAD_HEADER))
    # Every error the format names.
    s("missing_column", recordings(
        trials="trial,subject,set,display_time_s\nt1,a,1,0.5\n"))
    s("column_twice", recordings(
        eye="trial,time_s,x_px,valid,valid\nt1,0,0,1,1\n"))
    s("empty_trials", recordings(trials=""))
    s("only_comments", recordings(eye="# nothing\n\n"))
    s("field_count", recordings(eye="trial,time_s,x_px,valid\nt1,0,1,5,1\n"))
    s("not_a_number", recordings(eye="trial,time_s,x_px,valid\nt1,0,1.5.2,1\n"))
    s("nan_and_inf", recordings(eye="trial,time_s,x_px,valid\nt1,inf,nan,1\n"))
    s("out_of_double_range",
      recordings(eye="trial,time_s,x_px,valid\nt1,0,1e400,1\n"))
    s("empty_number", recordings(eye="trial,time_s,x_px,valid\nt1,,0,1\n"))
    s("set_not_integer", recordings(
        trials="trial,subject,set,angle_deg,display_time_s\nt1,a,1.5,30,1\n"))
    s("valid_not_0_or_1", recordings(eye="trial,time_s,x_px,valid\nt1,0,0,2\n"))
    s("angle_over_90", recordings(
        trials="trial,subject,set,angle_deg,display_time_s\nt1,a,1,90.5,1\n"))
    s("display_time_zero", recordings(
        trials="trial,subject,set,angle_deg,display_time_s\nt1,a,1,30,0\n"))
    s("empty_id", recordings(
        trials='trial,subject,set,angle_deg,display_time_s\n"",a,1,30,1\n'))
    s("duplicate_id", recordings(trials=TRIALS + "t1,bob,2,10,1\n"))
    s("unknown_trial", recordings(eye="trial,time_s,x_px,valid\nt9,0,0,1\n"))
    s("time_not_increasing", recordings(
        eye="trial,time_s,x_px,valid\nt1,0.1,0,1\nt1,0.05,0,1\n"))
    s("unterminated_quote", recordings(trials=TRIALS + '"t3,a,1,0,1\n'))
    s("text_after_quote", recordings(trials=TRIALS + '"t3"x,a,1,0,1\n'))
    s("quote_inside_field", recordings(trials=TRIALS + 't"3,a,1,0,1\n'))
    # Truncated and garbled.
    whole = recordings()
    s("truncated_in_head", whole[:len(whole) - 20])
    s("truncated_in_eye", whole[:len(TRIALS) + 30])
    s("no_separators", (TRIALS + EYE + HEAD).encode())
    s("garbled_bytes", bytes(b ^ 0x20 if i % 17 == 5 else b
                             for i, b in enumerate(whole)))


def main():
    script_seeds()
    model_file_seeds()
    recordings_seeds()
    return 0


if __name__ == "__main__":
    sys.exit(main())
