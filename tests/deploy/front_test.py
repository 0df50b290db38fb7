#!/usr/bin/python3
"""The pod's front (deploy/nginx/nginx.conf) against HTTP/2 rapid reset.

headeye-server runs on a loopback port with nginx in front of it, both with
the pod's settings (only the addresses and nginx's /tmp paths moved). One
attacker connection (bench/fault/rapid_reset.py, from 127.0.0.2) sends
HEADERS then RST_STREAM in a loop for 10 s while a well-behaved client
(from 127.0.0.1) makes Plan calls through the front. Checked: the
attacker's connection is closed with a GOAWAY, the server's resident memory
stays within 64 MiB of its baseline, and at least 99 % of the good client's
calls succeed. HEADEYE_FRONT_DIRECT=1 also runs the attack against the
server itself and prints the figures (nothing is asserted there).

Environment: HEADEYE_SERVER (set by tests/deploy/CMakeLists.txt). Needs
nginx and python3-h2, python3-grpcio.
"""

import json
import os
import pathlib
import re
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import grpc

ROOT = pathlib.Path(__file__).resolve().parents[2]
SERVER = os.environ.get("HEADEYE_SERVER", "")
ATTACK = ROOT / "bench" / "fault" / "rapid_reset.py"
NGINX_CONF = ROOT / "deploy" / "nginx" / "nginx.conf"
ATTACK_SECONDS = 10


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, timeout=20):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            return True
        except OSError:
            time.sleep(0.05)
    return False


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        return int(re.search(r"VmRSS:\s+(\d+) kB", f.read()).group(1))


def plan_request():
    # GazeRequest{angle_deg: 20, display_time_s: 1, fps: 60}.
    return (b"\x09" + struct.pack("<d", 20.0) + b"\x11" + struct.pack("<d", 1.0)
            + b"\x19" + struct.pack("<d", 60.0))


class GoodClient(threading.Thread):
    """Plan calls one after another on one channel until stopped."""

    def __init__(self, port):
        super().__init__(daemon=True)
        self.port = port
        self.ok = 0
        self.failed = 0
        self.errors = {}
        self.stop = threading.Event()

    def run(self):
        with grpc.insecure_channel(f"127.0.0.1:{self.port}") as channel:
            plan = channel.unary_unary("/headeye.v1.HeadEyeService/Plan")
            while not self.stop.is_set():
                try:
                    plan(plan_request(), timeout=5)
                    self.ok += 1
                except grpc.RpcError as e:
                    self.failed += 1
                    key = f"{e.code()}: {e.details()}"
                    self.errors[key] = self.errors.get(key, 0) + 1
                time.sleep(0.01)


def attack(port, seconds):
    out = subprocess.run(
        ["/usr/bin/python3", str(ATTACK), "--target", f"127.0.0.1:{port}",
         "--seconds", str(seconds), "--source", "127.0.0.2"],
        capture_output=True, text=True, timeout=seconds + 30)
    if out.returncode != 0:
        raise AssertionError(f"rapid_reset.py failed: {out.stderr}")
    return json.loads(out.stdout)


class FrontTest(unittest.TestCase):
    def setUp(self):
        if not SERVER:
            self.skipTest("HEADEYE_SERVER is not set")
        self.nginx = shutil.which("nginx") or "/usr/sbin/nginx"
        self.assertTrue(os.path.exists(self.nginx), "nginx is not installed")
        self.dir = tempfile.mkdtemp(prefix="headeye-front-")
        self.server_port = free_port()
        self.front_port = free_port()
        self.server = subprocess.Popen(
            [SERVER, f"--listen=127.0.0.1:{self.server_port}", "--log_level=warn"],
            stderr=subprocess.DEVNULL)
        self.assertTrue(wait_for_port(self.server_port))
        conf = NGINX_CONF.read_text()
        conf = conf.replace("0.0.0.0:50051", f"127.0.0.1:{self.front_port}")
        conf = conf.replace("127.0.0.1:50052", f"127.0.0.1:{self.server_port}")
        conf = conf.replace("/tmp/nginx", self.dir)
        (pathlib.Path(self.dir) / "nginx.conf").write_text(conf)
        self.front = subprocess.Popen(
            [self.nginx, "-p", self.dir, "-c", f"{self.dir}/nginx.conf",
             "-g", "daemon off;"], stderr=subprocess.DEVNULL)
        self.assertTrue(wait_for_port(self.front_port))

    def tearDown(self):
        for p in (getattr(self, "front", None), getattr(self, "server", None)):
            if p is not None and p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=15)
                except subprocess.TimeoutExpired:
                    p.kill()
        shutil.rmtree(getattr(self, "dir", ""), ignore_errors=True)

    def run_attack(self, port):
        # Warm both paths first, so the baseline holds their allocations.
        warm = GoodClient(port)
        warm.start()
        time.sleep(1)
        warm.stop.set()
        warm.join()
        baseline = rss_kib(self.server.pid)
        good = GoodClient(port)
        good.start()
        result = attack(port, ATTACK_SECONDS)
        # The attacker may reconnect at once; time the good client over the
        # whole window regardless.
        remaining = ATTACK_SECONDS - result["seconds"]
        if remaining > 0:
            time.sleep(remaining)
        peak = rss_kib(self.server.pid)
        good.stop.set()
        good.join()
        return result, baseline, peak, good

    def test_rapid_reset_through_the_front(self):
        result, baseline, peak, good = self.run_attack(self.front_port)
        total = good.ok + good.failed
        print(f"\nfront: attacker {json.dumps(result)}; server RSS "
              f"{baseline} -> {peak} KiB; good client {good.ok}/{total} OK "
              f"{good.errors}", file=sys.stderr)
        self.assertTrue(result["goaway"], result)
        self.assertTrue(result["closed"], result)
        self.assertLess(peak - baseline, 64 * 1024)
        self.assertGreater(total, 100)
        self.assertGreaterEqual(good.ok / total, 0.99, good.errors)

    def test_direct_for_comparison(self):
        if not os.environ.get("HEADEYE_FRONT_DIRECT"):
            self.skipTest("set HEADEYE_FRONT_DIRECT=1 to measure the server alone")
        result, baseline, peak, good = self.run_attack(self.server_port)
        total = good.ok + good.failed
        print(f"\ndirect: attacker {json.dumps(result)}; server RSS "
              f"{baseline} -> {peak} KiB; good client {good.ok}/{total} OK "
              f"{good.errors}", file=sys.stderr)


if __name__ == "__main__":
    unittest.main()
