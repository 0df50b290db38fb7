#!/usr/bin/python3
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
"""HTTP/2 rapid reset (CVE-2023-44487) from one connection: HEADERS for a
headeye.v1 call, then RST_STREAM(CANCEL) at once, in a loop, for --seconds
or until the peer closes the connection. Prints one JSON object: streams
opened and reset, whether a GOAWAY came (and its error code, last stream
id), and when the connection was closed.

  rapid_reset.py --target 127.0.0.1:50051 --seconds 10

Needs python3-h2 (Debian) and a plaintext (h2c) target.
"""
import argparse
import json
import socket
import sys
import time

import h2.config
import h2.connection
import h2.events
import h2.exceptions


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--target", required=True, help="host:port (h2c)")
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--path", default="/headeye.v1.HeadEyeService/Synthesize")
    parser.add_argument("--batch", type=int, default=100,
                        help="streams written per send")
    parser.add_argument("--source", default="",
                        help="local address to connect from, e.g. 127.0.0.2")
    args = parser.parse_args()
    host, port = args.target.rsplit(":", 1)
    sock = socket.create_connection(
        (host, int(port)), timeout=5,
        source_address=(args.source, 0) if args.source else None)
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    conn = h2.connection.H2Connection(
        config=h2.config.H2Configuration(client_side=True, header_encoding="utf-8"))
    conn.initiate_connection()
    sock.sendall(conn.data_to_send())
    headers = [(":method", "POST"), (":scheme", "http"), (":path", args.path),
               (":authority", args.target), ("content-type", "application/grpc"),
               ("te", "trailers")]
    result = {"target": args.target, "streams_reset": 0, "goaway": False,
              "goaway_error": None, "goaway_last_stream_id": None,
              "closed": False, "closed_after_s": None, "error": None}
    start = time.monotonic()
    inbound = bytearray()

    def scan_for_goaway(data):
        # The frames read, parsed here too: h2 drops the events of a read in
        # which it meets a frame it refuses after the GOAWAY.
        inbound.extend(data)
        while len(inbound) >= 9:
            length = int.from_bytes(inbound[0:3], "big")
            if len(inbound) < 9 + length:
                return
            if inbound[3] == 7 and length >= 8 and not result["goaway"]:
                result["goaway"] = True
                result["goaway_last_stream_id"] = int.from_bytes(
                    inbound[9:13], "big") & 0x7FFFFFFF
                result["goaway_error"] = int.from_bytes(inbound[13:17], "big")
                result["goaway_after_s"] = round(time.monotonic() - start, 3)
            del inbound[:9 + length]

    def read_events():
        sock.setblocking(False)
        try:
            while True:
                data = sock.recv(65536)
                if not data:
                    return False
                scan_for_goaway(data)
                conn.receive_data(data)
        except BlockingIOError:
            return True
        except h2.exceptions.ProtocolError:
            # Frames after the peer's GOAWAY (h2 has closed the connection).
            return not result["goaway"]
        except (ConnectionError, OSError):
            return False
        finally:
            sock.setblocking(True)
            sock.settimeout(5)

    stream_id = 1
    alive = True
    while alive and time.monotonic() - start < args.seconds:
        try:
            for _ in range(args.batch):
                conn.send_headers(stream_id, headers, end_stream=False)
                conn.reset_stream(stream_id, error_code=8)  # CANCEL
                stream_id += 2
                result["streams_reset"] += 1
            sock.sendall(conn.data_to_send())
        except (h2.exceptions.ProtocolError, h2.exceptions.StreamClosedError) as e:
            # After a GOAWAY h2 refuses new streams itself.
            result["error"] = type(e).__name__
            alive = read_events() and not result["goaway"]
            break
        except (ConnectionError, OSError, socket.timeout) as e:
            result["error"] = type(e).__name__
            alive = False
            break
        alive = read_events()
        if result["goaway"]:
            # Keep reading until the peer closes (it may let in-flight
            # streams finish first).
            deadline = time.monotonic() + 5
            while alive and time.monotonic() < deadline:
                time.sleep(0.05)
                alive = read_events()
            break
    if not alive:
        result["closed"] = True
        result["closed_after_s"] = round(time.monotonic() - start, 3)
    result["seconds"] = round(time.monotonic() - start, 3)
    sock.close()
    json.dump(result, sys.stdout)
    print()


if __name__ == "__main__":
    main()
