#!/usr/bin/python3
# Copyright 2026 The headeye Authors.
# SPDX-License-Identifier: Apache-2.0
"""Log floods against a real headeye-server started here on a free loopback
port; prints how many bytes or lines of log each produced per second.

  log_flood.py --server build/server/headeye-server --mode names --format text
  log_flood.py --server build/server/headeye-server --mode tls \\
      --tls_cert cert.pem --tls_key key.pem

names: Plan calls naming a --name_bytes model (refused, each a warn line)
for --seconds. tls: plaintext connections to the server's TLS port (each a
gRPC handshake error line) for --seconds.
"""
import argparse
import socket
import struct
import subprocess
import tempfile
import time

import grpc


def varint(n):
    out = b""
    while True:
        low = n & 0x7F
        n >>= 7
        out += bytes([low | (0x80 if n else 0)])
        if not n:
            return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--server", required=True)
    parser.add_argument("--mode", choices=("names", "tls"), default="names")
    parser.add_argument("--format", choices=("text", "json"), default="text")
    parser.add_argument("--seconds", type=float, default=10)
    parser.add_argument("--name_bytes", type=int, default=400000)
    parser.add_argument("--tls_cert", default="")
    parser.add_argument("--tls_key", default="")
    args = parser.parse_args()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    argv = [args.server, f"--listen=127.0.0.1:{port}", f"--log_format={args.format}"]
    if args.mode == "tls":
        argv += [f"--tls_cert={args.tls_cert}", f"--tls_key={args.tls_key}"]
    log = tempfile.TemporaryFile()
    server = subprocess.Popen(argv, stderr=log)
    time.sleep(1)
    count = 0
    start = time.monotonic()
    if args.mode == "names":
        name = b"m" * args.name_bytes
        request = (b"\x09" + struct.pack("<d", 20.0) + b"\x11" + struct.pack("<d", 1.0)
                   + b"\x19" + struct.pack("<d", 60.0) + b"\x32" + varint(len(name)) + name)
        channel = grpc.insecure_channel(
            f"127.0.0.1:{port}", options=[("grpc.max_send_message_length", -1)])
        plan = channel.unary_unary("/headeye.v1.HeadEyeService/Plan")
        while time.monotonic() - start < args.seconds:
            try:
                plan(request, timeout=5)
            except grpc.RpcError:
                count += 1
    else:
        while time.monotonic() - start < args.seconds:
            c = socket.create_connection(("127.0.0.1", port))
            c.sendall(b"PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n" + b"\0" * 9)
            c.settimeout(2)
            try:
                c.recv(100)
            except OSError:
                pass
            c.close()
            count += 1
    elapsed = time.monotonic() - start
    server.terminate()
    server.wait()
    log.seek(0)
    text = log.read()
    lines = text.split(b"\n")
    grpc_lines = sum(1 for line in lines if b" grpc " in line or b'"grpc"' in line)
    what = "refused calls" if args.mode == "names" else "plaintext connections"
    print(f"{args.mode} ({args.format}): {count} {what} in {elapsed:.1f} s; log "
          f"{len(text)} bytes ({len(text) / elapsed:.0f} B/s), {len(lines) - 1} lines, "
          f"{grpc_lines} from gRPC ({grpc_lines / elapsed:.1f}/s)")


if __name__ == "__main__":
    main()
