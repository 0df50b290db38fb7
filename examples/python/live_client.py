#!/usr/bin/env python3
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
"""A live session from Python (docs/live.md): many characters on one
headeye.v1 Live stream, driven by a game clock.

Uses Debian's python3-grpcio and python3-protobuf (run it with
/usr/bin/python3) and the stubs headeye_client.py uses (HEADEYE_PYTHON_STUBS,
see there).

    HEADEYE_PYTHON_STUBS=build/proto/python /usr/bin/python3 \\
        examples/python/live_client.py --target 127.0.0.1:50051

With no --input it plays a small game: --npcs characters (NATURAL, 60 fps,
blinks) for --seconds at 60 Hz, a few random look-ats a tick. With
--input FILE.jsonl it sends that file's LiveInputs instead, one in proto3
JSON a line (what `headeye live` reads). Either way it prints every frame as
it arrives, one JSON object a line: the character's "id", then the frame's
fields by their proto names (what `headeye live --format jsonl` prints).
Errors: one line on stderr with the gRPC code, message and the field the
server named (the headeye-field trailer); exit 1.
"""

import argparse
import json
import os
import queue
import random
import sys
import threading

import grpc
from google.protobuf import json_format

sys.path.append(os.environ.get("HEADEYE_PYTHON_STUBS",
                               os.path.dirname(os.path.abspath(__file__))))

from headeye.v1 import headeye_pb2  # noqa: E402
from headeye.v1 import headeye_pb2_grpc  # noqa: E402


def game(npcs, seconds, seed):
    """The LiveInputs of a small game loop at 60 Hz."""
    rng = random.Random(seed)
    last = [-1.0] * npcs
    ticks = int(seconds * 60 + 1e-9)
    for tick in range(ticks + 1):
        now = tick / 60.0
        message = headeye_pb2.LiveInput(advance_to_s=now)
        if tick == 0:
            for i in range(npcs):
                c = message.add.add(id=i + 1, start_s=0.0)
                c.script.fps = 60
                c.script.mode = headeye_pb2.SYNTHESIS_MODE_NATURAL
                c.script.blinks = True
                c.script.seed = 100 + i
        for _ in range(max(1, npcs // 20)):
            i = rng.randrange(npcs)
            onset = max(last[i] + 0.05, now + rng.uniform(0.05, 0.3))
            last[i] = onset
            e = message.events.add(id=i + 1)
            e.target.onset_s = onset
            e.target.yaw_deg = rng.uniform(-60, 60)
            e.target.pitch_deg = rng.uniform(-20, 20)
        yield message


def from_file(path):
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.strip():
                yield json_format.Parse(line, headeye_pb2.LiveInput())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--target", default="127.0.0.1:50051")
    parser.add_argument("--input", help="LiveInputs, one JSON a line")
    parser.add_argument("--npcs", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=2.0)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--deadline", type=float, default=30.0,
                        help="seconds to wait for the server to connect")
    args = parser.parse_args()
    inputs = from_file(args.input) if args.input else game(
        args.npcs, args.seconds, args.seed)

    channel = grpc.insecure_channel(args.target)
    try:
        grpc.channel_ready_future(channel).result(timeout=args.deadline)
    except grpc.FutureTimeoutError:
        print(f"UNAVAILABLE: could not connect to {args.target} within the "
              f"deadline of {args.deadline:g}s", file=sys.stderr)
        return 1
    stub = headeye_pb2_grpc.HeadEyeServiceStub(channel)
    # One input at a time: the next goes once the answer to the last has
    # arrived, as a game loop would (and as the server reads them).
    outbox = queue.Queue()
    done = object()

    def requests():
        while True:
            item = outbox.get()
            if item is done:
                return
            yield item

    call = stub.Live(requests())
    out = sys.stdout
    try:
        for message in inputs:
            outbox.put(message)
            answer = next(call)
            for c in answer.characters:
                for frame in c.frames:
                    fields = json_format.MessageToDict(
                        frame, preserving_proto_field_name=True,
                        including_default_value_fields=True)
                    out.write(json.dumps({"id": c.id, **fields},
                                         separators=(",", ":")) + "\n")
        outbox.put(done)
        for _ in call:
            pass
    except grpc.RpcError as e:
        outbox.put(done)
        field = dict(e.trailing_metadata() or ()).get("headeye-field", "")
        print(f"{e.code().name}: {e.details()}"
              + (f" [field {field}]" if field else ""), file=sys.stderr)
        return 1
    except StopIteration:
        print("UNAVAILABLE: the session's stream ended", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
