#!/usr/bin/env python3
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
"""An independent headeye.v1 client: streams one clip from a headeye-server
and prints it as CSV (or prints the plan).

Uses Debian's python3-grpcio and python3-protobuf (run it with
/usr/bin/python3) and stubs generated from proto/headeye/v1/headeye.proto by
protoc and grpc_python_plugin: by the CMake build (into BUILD/proto/python;
point HEADEYE_PYTHON_STUBS there), by the installed package (beside this
file, PREFIX/share/headeye/python, where it looks without
HEADEYE_PYTHON_STUBS) or by generate_stubs.sh [OUT_DIR] (into this
directory by default). Stubs are never committed.

    HEADEYE_PYTHON_STUBS=build/proto/python /usr/bin/python3 \
        examples/python/headeye_client.py --target 127.0.0.1:50051 \
        --angle 55 --display-time 2.0 --fps 60 --mode paper

Output: a header, then one line per frame:
index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase
with numbers in the shortest form that reads back to the exact doubles the
server sent, spelled as the headeye CLI spells them (C++ std::to_chars:
"55", "1e-04"), so the output is byte-identical to `headeye synth`. Errors: one line on stderr with the
gRPC code and message, exit status 1 (2 for bad arguments).

Like the headeye CLI, the client waits for the server within --deadline: a
server that is still starting (or restarting) is waited for rather than
failing the call at once, and one that does not accept a connection in time
is "UNAVAILABLE: could not connect to TARGET within the deadline of Ns". The
call then runs with wait_for_ready=True and what is left of the deadline.
(It makes one call and does not resume a broken stream: the headeye CLI and
the C++ client library do.)

--model NAME asks for a model the server serves (ListModels; for a script it
replaces the script's own). --tls-ca FILE calls the server over TLS, trusting
that PEM CA bundle; --tls-cert FILE and --tls-key FILE add a client
certificate for a server that requires one (mutual TLS).

With --script FILE.json the client streams a gaze script instead
(SynthesizeScript): FILE.json is a headeye.v1.GazeScript in proto3 JSON
(read with google.protobuf.json_format, e.g. {"targets": [{"onsetS": 0.2,
"yawDeg": 30, "pitchDeg": 10}], "fps": 60, "blinks": true}), --start-frame
overrides its startFrame, and each line carries the script's fields too:
index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,eye_phase,head_phase,
head_pitch_deg,eye_pitch_deg,gaze_pitch_deg,eyelid_closure,target_index
"""

import argparse
import os
import sys
import time

import grpc
from google.protobuf import json_format

# Appended, not prepended: the stubs directory holds only headeye/v1, and
# whatever it holds can never shadow an installed package such as grpc.
sys.path.append(os.environ.get("HEADEYE_PYTHON_STUBS",
                               os.path.dirname(os.path.abspath(__file__))))

from headeye.v1 import headeye_pb2  # noqa: E402
from headeye.v1 import headeye_pb2_grpc  # noqa: E402

def format_shortest(value):
    """The shortest round-trip text of a double, as std::to_chars writes it:
    the shorter of fixed and scientific notation (fixed on a tie), "-0",
    "nan", "inf", "-inf"."""
    if value != value:
        return "nan"
    if value in (float("inf"), float("-inf")):
        return "inf" if value > 0 else "-inf"
    if value == 0:
        return "-0" if str(value).startswith("-") else "0"
    sign = "-" if value < 0 else ""
    magnitude = abs(value)
    # repr() gives the shortest round-trip digits; take them apart.
    mantissa, _, exponent_text = "{!r}".format(magnitude).partition("e")
    if exponent_text:
        exponent = int(exponent_text)
    else:
        exponent = 0
    int_part, _, frac_part = mantissa.partition(".")
    if frac_part == "0":
        frac_part = ""
    digits = (int_part + frac_part).lstrip("0")
    # The decimal exponent of the first significant digit.
    exponent += len(int_part.lstrip("0")) - 1 if int_part.strip("0") else \
        -(len(frac_part) - len(frac_part.lstrip("0")) + 1)
    digits = digits.rstrip("0") or "0"
    n = len(digits)
    scientific = digits[0] + ("." + digits[1:] if n > 1 else "") + "e" + \
        ("-" if exponent < 0 else "+") + "{:02d}".format(abs(exponent))
    if exponent >= n - 1:
        fixed = str(int(magnitude))
    elif exponent >= 0:
        fixed = digits[:exponent + 1] + "." + digits[exponent + 1:]
    else:
        fixed = "0." + "0" * (-exponent - 1) + digits
    return sign + (fixed if len(fixed) <= len(scientific) else scientific)


MODES = {
    "gaze_locked": headeye_pb2.SYNTHESIS_MODE_GAZE_LOCKED,
    "natural": headeye_pb2.SYNTHESIS_MODE_NATURAL,
    "paper": headeye_pb2.SYNTHESIS_MODE_PAPER,
    "unspecified": headeye_pb2.SYNTHESIS_MODE_UNSPECIFIED,
}
HEADER = ("index,time_s,head_yaw_deg,eye_yaw_deg,gaze_yaw_deg,"
          "eye_phase,head_phase")


def phase_name(enum, value, prefix):
    """EYE_PHASE_SACCADE -> SACCADE, as the headeye CLI prints phases."""
    return enum.Name(value)[len(prefix):]


def frame_row(frame):
    return ",".join([
        str(frame.index),
        format_shortest(frame.time_s),
        format_shortest(frame.head_yaw_deg),
        format_shortest(frame.eye_yaw_deg),
        format_shortest(frame.gaze_yaw_deg),
        phase_name(headeye_pb2.EyePhase, frame.eye_phase, "EYE_PHASE_"),
        phase_name(headeye_pb2.HeadPhase, frame.head_phase, "HEAD_PHASE_"),
    ])


SCRIPT_HEADER = HEADER + (",head_pitch_deg,eye_pitch_deg,gaze_pitch_deg,"
                          "eyelid_closure,target_index")


def script_frame_row(frame):
    return ",".join([
        frame_row(frame),
        format_shortest(frame.head_pitch_deg),
        format_shortest(frame.eye_pitch_deg),
        format_shortest(frame.gaze_pitch_deg),
        format_shortest(frame.eyelid_closure),
        str(frame.target_index),
    ])


def read_script(path, start_frame):
    """The GazeScript in proto3 JSON at `path`; ValueError if unreadable."""
    try:
        with open(path, encoding="utf-8") as f:
            script = json_format.Parse(f.read(), headeye_pb2.GazeScript())
    except (OSError, json_format.ParseError) as error:
        raise ValueError(str(error)) from error
    if start_frame is not None:
        script.start_frame = start_frame
    return script


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--target", default="127.0.0.1:50051",
                        help="headeye-server host:port")
    parser.add_argument("--angle", type=float,
                        help="target yaw, degrees, [-90, 90]")
    parser.add_argument("--display-time", type=float,
                        help="how long the target is shown, seconds, (0, 60]")
    parser.add_argument("--fps", type=float,
                        help="output frame rate, Hz, (0, 1000]")
    parser.add_argument("--script", metavar="FILE.json",
                        help="stream this gaze script (a GazeScript in "
                        "proto3 JSON) instead of one shift")
    parser.add_argument("--mode", choices=sorted(MODES), default="gaze_locked")
    parser.add_argument("--start-frame", type=int, default=None,
                        help="first frame, 0-based, < N")
    parser.add_argument("--deadline", type=float, default=30.0,
                        help="deadline of the call, seconds, > 0: the wait "
                        "for a connection and the call together")
    parser.add_argument("--plan", action="store_true",
                        help="print the plan (text format) instead of frames")
    parser.add_argument("--model", default=None,
                        help="a model the server serves, by name; \"\" or "
                        "unset: the built-in paper tables (for a script: "
                        "the script's own)")
    parser.add_argument("--tls-ca", metavar="FILE",
                        help="PEM CA bundle that signed the server's "
                        "certificate: call the server over TLS")
    parser.add_argument("--tls-cert", metavar="FILE",
                        help="PEM client certificate (mutual TLS), with "
                        "--tls-key and --tls-ca")
    parser.add_argument("--tls-key", metavar="FILE",
                        help="PEM private key of --tls-cert")
    args = parser.parse_args(argv)
    if (args.tls_cert is None) != (args.tls_key is None):
        parser.error("--tls-cert and --tls-key go together")
    if args.tls_cert is not None and args.tls_ca is None:
        parser.error("--tls-cert: needs --tls-ca (mutual TLS is TLS)")
    if args.script is None:
        missing = [flag for flag, value in (("--angle", args.angle),
                                            ("--display-time",
                                             args.display_time),
                                            ("--fps", args.fps))
                   if value is None]
        if missing:
            parser.error("the following arguments are required: " +
                         ", ".join(missing))
    return args


def open_channel(args):
    """A plaintext channel, or a TLS one from the --tls-* PEM files;
    ValueError naming the flag if a file cannot be read."""
    if args.tls_ca is None:
        return grpc.insecure_channel(args.target)

    def read(flag, path):
        if path is None:
            return None
        try:
            with open(path, "rb") as f:
                return f.read()
        except OSError as error:
            raise ValueError("%s: %s" % (flag, error)) from error
    credentials = grpc.ssl_channel_credentials(
        root_certificates=read("--tls-ca", args.tls_ca),
        private_key=read("--tls-key", args.tls_key),
        certificate_chain=read("--tls-cert", args.tls_cert))
    return grpc.secure_channel(args.target, credentials)


class NotConnected(Exception):
    """The channel did not connect within the deadline."""


def wait_for_server(channel, target, deadline_s):
    """Waits up to deadline_s for the channel to connect (gRPC reconnects
    meanwhile with its own backoff); returns the seconds left of the
    deadline, or raises NotConnected."""
    start = time.monotonic()
    try:
        grpc.channel_ready_future(channel).result(timeout=deadline_s)
    except grpc.FutureTimeoutError:
        raise NotConnected("could not connect to %s within the deadline of "
                           "%gs" % (target, deadline_s)) from None
    # A call with no time left ends DEADLINE_EXCEEDED, as it should.
    return max(deadline_s - (time.monotonic() - start), 1e-3)


def stream_script(stub, script, deadline, out):
    """Writes every frame of every FrameChunk, the header with the first."""
    header_written = False
    for chunk in stub.SynthesizeScript(script, timeout=deadline,
                                       wait_for_ready=True):
        if not header_written:
            out.write(SCRIPT_HEADER + "\n")
            header_written = True
        out.write("".join(script_frame_row(f) + "\n" for f in chunk.frames))


def main(argv=None):
    args = parse_args(argv)
    if args.deadline <= 0:
        print("headeye_client: --deadline: must be > 0", file=sys.stderr)
        return 2
    script = None
    if args.script is not None:
        try:
            script = read_script(args.script, args.start_frame)
        except ValueError as error:
            print("headeye_client: --script: %s" % error, file=sys.stderr)
            return 2
    else:
        request = headeye_pb2.GazeRequest(
            angle_deg=args.angle, display_time_s=args.display_time,
            fps=args.fps, mode=MODES[args.mode],
            start_frame=args.start_frame or 0)
    if args.model is not None:
        (script if script is not None else request).model = args.model
    try:
        channel = open_channel(args)
    except ValueError as error:
        print("headeye_client: %s" % error, file=sys.stderr)
        return 2
    with channel:
        stub = headeye_pb2_grpc.HeadEyeServiceStub(channel)
        try:
            left = wait_for_server(channel, args.target, args.deadline)
            if script is not None:
                stream_script(stub, script, left, sys.stdout)
                return 0
            if args.plan:
                print(stub.Plan(request, timeout=left, wait_for_ready=True),
                      end="")
                return 0
            out = sys.stdout
            # The header goes with the first frame, so a call rejected up
            # front prints nothing but its error.
            header_written = False
            for frame in stub.Synthesize(request, timeout=left,
                                         wait_for_ready=True):
                if not header_written:
                    out.write(HEADER + "\n")
                    header_written = True
                out.write(frame_row(frame) + "\n")
        except NotConnected as error:
            print("headeye_client: UNAVAILABLE: %s" % error, file=sys.stderr)
            return 1
        except BrokenPipeError:
            return 1  # The reader went away (e.g. `| head`).
        except grpc.RpcError as error:
            sys.stdout.flush()
            print("headeye_client: %s: %s" % (error.code().name,
                                              error.details()),
                  file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
