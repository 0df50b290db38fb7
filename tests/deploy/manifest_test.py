#!/usr/bin/python3
"""Checks deploy/k8s against the real server, the Dockerfile and itself.

The manifests are parsed as YAML and every claim that could drift from the
code is compared with its source: the server's flags and defaults come from
`headeye-server --helpfull` (so a renamed or removed flag, or a changed
default, fails here rather than in a crash-looping pod), the user and port
from the Dockerfile, and the server is started with the Deployment's own
arguments (only --listen moved to a free loopback port) to show that it
accepts them, turns healthy, and exits 0 on SIGTERM.

Environment: HEADEYE_SERVER and HEADEYE_CLI, the two binaries (set by
tests/deploy/CMakeLists.txt).
"""

import hashlib
import os
import pathlib
import re
import signal
import socket
import subprocess
import time
import unittest

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[2]
K8S = ROOT / "deploy" / "k8s"
SERVER = os.environ.get("HEADEYE_SERVER", "")
CLI = os.environ.get("HEADEYE_CLI", "")

_DURATION_UNITS = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0, "m": 60.0, "h": 3600.0}


def parse_duration(text):
    """Seconds in an absl duration ("10s", "1m30s", "250ms", "0", "inf")."""
    text = text.strip().strip('"')
    if text in ("inf", "+inf"):
        return float("inf")
    if text == "0":
        return 0.0
    parts = re.findall(r"(\d+(?:\.\d*)?|\.\d+)(ns|us|ms|s|m|h)", text)
    if not parts or "".join(n + u for n, u in parts) != text:
        raise ValueError(f"not an absl duration: {text!r}")
    return sum(float(n) * _DURATION_UNITS[u] for n, u in parts)


def server_flags():
    """{flag name: (help text, default as printed)} from --helpfull."""
    run = subprocess.run([SERVER, "--helpfull"], capture_output=True, text=True, timeout=30)
    text = run.stdout + run.stderr
    flags = {}
    blocks = re.split(r"\n(?=    --\w)", text)
    for block in blocks:
        # The last flag's block runs on into the usage footer, so the match
        # stops at the first "); default: ...;".
        match = re.match(r"\s*--(\w+) \((.*?)\);\s+default: ([^\n]*?);", block, re.DOTALL)
        if match:
            help_text = " ".join(match.group(2).split())
            flags[match.group(1)] = (help_text, match.group(3).strip())
    return flags


def parse_args(args):
    """{name: value} of `--name=value` arguments; a bare `--name` is "true".

    Names are given with underscores, as absl spells them; the server also
    takes dashes (--shutdown-grace), so those are rewritten the same way.
    """
    parsed = {}
    for arg in args:
        match = re.fullmatch(r"--([\w-]+)(?:=(.*))?", arg)
        if not match:
            raise ValueError(f"argument {arg!r} is not --name=value")
        name = match.group(1).replace("-", "_")
        parsed[name] = match.group(2) if match.group(2) is not None else "true"
    return parsed


def parse_quantity(text):
    """A Kubernetes quantity as a float (CPU in cores, memory in bytes)."""
    text = str(text)
    suffixes = {"m": 1e-3, "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "k": 1e3, "M": 1e6, "G": 1e9}
    for suffix, factor in suffixes.items():
        if text.endswith(suffix):
            return float(text[: -len(suffix)]) * factor
    return float(text)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def load_manifests():
    kustomization = yaml.safe_load((K8S / "kustomization.yaml").read_text())
    docs = {}
    for name in kustomization["resources"]:
        for doc in yaml.safe_load_all((K8S / name).read_text()):
            if doc:
                docs[(doc["kind"], doc["metadata"]["name"])] = doc
    return kustomization, docs


def dockerfile():
    """The runtime stage's USER, EXPOSE, ENTRYPOINT and CMD."""
    text = (ROOT / "Dockerfile").read_text()
    runtime = text.split("\nFROM ")[-1]
    user = re.search(r"^USER (\d+):(\d+)$", runtime, re.M)
    expose = re.findall(r"^EXPOSE (\d+)$", runtime, re.M)
    entrypoint = re.search(r"^ENTRYPOINT (\[.*\])$", runtime, re.M)
    cmd = re.search(r"^CMD (\[.*\])$", runtime, re.M)
    return {
        "uid": int(user.group(1)),
        "gid": int(user.group(2)),
        "expose": [int(p) for p in expose],
        "entrypoint": yaml.safe_load(entrypoint.group(1)),
        "cmd": yaml.safe_load(cmd.group(1)),
    }


class ManifestTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not SERVER or not CLI:
            raise RuntimeError("set HEADEYE_SERVER and HEADEYE_CLI")
        cls.kustomization, cls.docs = load_manifests()
        cls.flags = server_flags()
        cls.image = dockerfile()
        cls.deployment = cls.docs[("Deployment", "headeye")]
        cls.pod = cls.deployment["spec"]["template"]["spec"]
        containers = {c["name"]: c for c in cls.pod["containers"]}
        cls.container = containers["headeye-server"]
        cls.front = containers["front"]
        cls.args = parse_args(cls.container["args"])
        cls.nginx = (ROOT / "deploy" / "nginx" / "nginx.conf").read_text()

    def effective(self, flag):
        """The flag's value in the Deployment, else the server's default."""
        if flag in self.args:
            return self.args[flag]
        return self.flags[flag][1].strip('"')

    def container_port(self):
        (port,) = self.front["ports"]
        return port

    def test_kustomization_lists_every_manifest(self):
        files = sorted(p.name for p in K8S.glob("*.yaml") if p.name != "kustomization.yaml")
        self.assertEqual(sorted(self.kustomization["resources"]), files)
        self.assertEqual(self.kustomization["namespace"], "headeye")
        names = [i["name"] for i in self.kustomization["images"]]
        self.assertIn(self.container["image"].split(":")[0], names)
        for doc in self.docs.values():
            self.assertNotIn("namespace", doc["metadata"], "kustomization.yaml sets it")

    def test_helpfull_was_parsed(self):
        # The parse itself is checked, so that an empty result cannot make the
        # flag checks below pass vacuously.
        for flag in ("listen", "max_concurrent_streams", "shutdown_grace",
                     "max_connection_age", "log_level"):
            self.assertIn(flag, self.flags, f"--{flag} is not in headeye-server --helpfull")

    def test_every_argument_is_a_server_flag_with_a_valid_value(self):
        for name, value in self.args.items():
            self.assertIn(name, self.flags, f"the Deployment passes --{name}, which the server lacks")
        self.assertRegex(self.args["listen"], r"^127\.0\.0\.1:\d+$",
                         "the server listens on loopback; the front takes the pod's port")
        self.assertGreater(int(self.args["max_concurrent_streams"]), 0)
        self.assertIn(self.args["log_level"], ("trace", "debug", "info", "warn", "error"))
        self.assertIn(self.args["log_level"], self.flags["log_level"][0])
        for flag in ("shutdown_grace", "max_connection_age"):
            parse_duration(self.args[flag])

    def test_server_defaults_are_the_named_constants(self):
        # server/server_options.h names the defaults; --helpfull shows what
        # the binary really uses. Both must agree, and the manifest relies on
        # them where it leaves a flag out.
        header = (ROOT / "server" / "server_options.h").read_text()

        def constant(name):
            match = re.search(rf"\b{name}(?:\[\])? =\s*([^;]+);", header)
            self.assertIsNotNone(match, f"{name} is not in server/server_options.h")
            return match.group(1).strip()

        self.assertEqual(self.flags["listen"][1], constant("kDefaultListen"))
        self.assertEqual(int(self.flags["max_concurrent_streams"][1]),
                         int(constant("kDefaultMaxConcurrentStreams")))
        self.assertEqual(parse_duration(self.flags["shutdown_grace"][1]),
                         float(constant("kDefaultShutdownGraceSeconds")))
        self.assertEqual(parse_duration(self.flags["max_connection_age"][1]),
                         float(constant("kDefaultMaxConnectionAgeSeconds")))
        self.assertEqual(self.flags["log_level"][1], constant("kDefaultLogLevel"))
        self.assertEqual(int(constant("kDefaultPort")),
                         int(constant("kDefaultListen").strip('"').rsplit(":", 1)[1]))

    def test_max_connection_age_is_set(self):
        # 0 (the server's default) never closes a connection, so clients
        # would never re-resolve and never reach pods added by a scale-out.
        age = parse_duration(self.args["max_connection_age"])
        self.assertGreater(age, 0)
        self.assertLess(age, float("inf"))

    def test_ports_agree_everywhere(self):
        port = self.container_port()
        front_port = port["containerPort"]
        self.assertEqual(port["protocol"], "TCP")
        self.assertIn(front_port, self.image["expose"])
        default_port = int(self.flags["listen"][1].strip('"').rsplit(":", 1)[1])
        self.assertEqual(front_port, default_port,
                         "the image's HEALTHCHECK and clients assume the default port")
        # nginx listens on the pod's port and passes calls to the server's.
        self.assertRegex(self.nginx, rf"listen 0\.0\.0\.0:{front_port} http2;")
        self.assertIn(f"server {self.args['listen']};", self.nginx)
        for probe in ("startupProbe", "readinessProbe"):
            grpc = self.front[probe]["grpc"]
            self.assertEqual(grpc["port"], front_port, probe)
            # The server reports its overall health under the empty name.
            self.assertEqual(grpc.get("service", ""), "", probe)
        self.assertEqual(self.front["livenessProbe"]["tcpSocket"]["port"], front_port)
        # The server's own liveness asks its loopback address.
        command = self.container["livenessProbe"]["exec"]["command"]
        self.assertIn(f"--target={self.args['listen']}", command)
        self.assertNotIn("ports", self.container)
        for name in ("headeye", "headeye-headless"):
            service = self.docs[("Service", name)]
            (service_port,) = service["spec"]["ports"]
            self.assertIn(service_port["targetPort"], (port["name"], front_port), name)
            self.assertEqual(service_port["port"], front_port, name)

    def test_security_settings(self):
        for container in (self.container, self.front):
            with self.subTest(container["name"]):
                self.check_security(container["securityContext"])
        # nginx writes only under /tmp, an emptyDir.
        (mount,) = self.front["volumeMounts"]
        self.assertEqual(mount["mountPath"], "/tmp")
        self.assertNotRegex(self.nginx.replace("/tmp/nginx", ""), r"\s/(var|run|etc)/\S*;")

    def check_security(self, security):
        pod_security = self.pod["securityContext"]
        self.assertIs(pod_security["runAsNonRoot"], True)
        self.assertIs(security["runAsNonRoot"], True)
        self.assertEqual(pod_security["runAsUser"], self.image["uid"])
        self.assertEqual(pod_security["runAsGroup"], self.image["gid"])
        self.assertNotEqual(self.image["uid"], 0)
        self.assertIs(security["readOnlyRootFilesystem"], True)
        self.assertIs(security["allowPrivilegeEscalation"], False)
        self.assertIs(security.get("privileged", False), False)
        self.assertEqual(security["capabilities"]["drop"], ["ALL"])
        self.assertIs(self.pod["automountServiceAccountToken"], False)

    def test_resources(self):
        for container in (self.container, self.front):
            self.check_resources(container["resources"])

    def check_resources(self, resources):
        for kind in ("cpu", "memory"):
            request = parse_quantity(resources["requests"][kind])
            limit = parse_quantity(resources["limits"][kind])
            self.assertGreater(request, 0, kind)
            self.assertLessEqual(request, limit, kind)

    def pre_stop(self, container):
        hook = container.get("lifecycle", {}).get("preStop", {})
        if "exec" in hook:
            command = hook["exec"]["command"]
            self.assertEqual(command[0], "sleep")
            return float(command[1])
        if "sleep" in hook:
            return float(hook["sleep"]["seconds"])
        return 0.0

    def test_termination_grace_outlasts_the_server_shutdown(self):
        grace = parse_duration(self.effective("shutdown_grace"))
        drain = parse_duration(self.effective("drain_window"))
        server_stop = self.pre_stop(self.container) + drain + grace
        # The kubelet counts the preStop hook inside the grace period, so the
        # SIGKILL comes terminationGracePeriodSeconds after the hook starts.
        self.assertGreater(self.pod["terminationGracePeriodSeconds"], server_stop)
        # The front (SIGTERM is nginx's fast stop) outlives the server's stop
        # and goes before the SIGKILL.
        front_stop = self.pre_stop(self.front)
        self.assertGreater(front_stop, server_stop)
        self.assertGreater(self.pod["terminationGracePeriodSeconds"], front_stop)

    def test_services(self):
        labels = self.deployment["spec"]["template"]["metadata"]["labels"]
        selector = self.deployment["spec"]["selector"]["matchLabels"]
        self.assertTrue(selector.items() <= labels.items())
        headless = self.docs[("Service", "headeye-headless")]["spec"]
        normal = self.docs[("Service", "headeye")]["spec"]
        self.assertEqual(headless["clusterIP"], "None")
        self.assertNotEqual(normal.get("clusterIP"), "None")
        self.assertEqual(normal.get("type", "ClusterIP"), "ClusterIP")
        for spec in (headless, normal):
            self.assertTrue(spec["selector"].items() <= labels.items())
            self.assertFalse(spec.get("publishNotReadyAddresses", False))

    def test_autoscaler_and_disruption_budget(self):
        hpa = self.docs[("HorizontalPodAutoscaler", "headeye")]
        self.assertEqual(hpa["apiVersion"], "autoscaling/v2")
        target = hpa["spec"]["scaleTargetRef"]
        self.assertEqual((target["apiVersion"], target["kind"], target["name"]),
                         ("apps/v1", "Deployment", self.deployment["metadata"]["name"]))
        (metric,) = hpa["spec"]["metrics"]
        self.assertEqual(metric["resource"]["name"], "cpu")
        self.assertEqual(metric["resource"]["target"]["type"], "Utilization")
        self.assertIn("cpu", self.container["resources"]["requests"],
                      "CPU utilization is relative to the request")
        low, high = hpa["spec"]["minReplicas"], hpa["spec"]["maxReplicas"]
        self.assertGreaterEqual(low, 2)
        self.assertGreaterEqual(high, low)
        pdb = self.docs[("PodDisruptionBudget", "headeye")]
        self.assertEqual(pdb["apiVersion"], "policy/v1")
        labels = self.deployment["spec"]["template"]["metadata"]["labels"]
        self.assertTrue(pdb["spec"]["selector"]["matchLabels"].items() <= labels.items())
        # A drain must always be possible and must leave a pod serving.
        if "maxUnavailable" in pdb["spec"]:
            self.assertGreaterEqual(pdb["spec"]["maxUnavailable"], 1)
            self.assertLess(pdb["spec"]["maxUnavailable"], low)
        else:
            self.assertLess(pdb["spec"]["minAvailable"], low)
            self.assertGreaterEqual(pdb["spec"]["minAvailable"], 1)

    def test_image_entrypoint_and_default_listen(self):
        self.assertEqual(pathlib.PurePath(self.image["entrypoint"][0]).name, "headeye-server")
        cmd = parse_args(self.image["cmd"])
        self.assertEqual(cmd["listen"], f"0.0.0.0:{self.container_port()['containerPort']}")

    def model_files(self):
        """{key: path in the repository} of the ConfigMaps kustomize generates."""
        files = {}
        for generator in self.kustomization.get("configMapGenerator", []):
            for entry in generator["files"]:
                key, _, source = entry.rpartition("=")
                files[(generator["name"], key or pathlib.PurePath(source).name)] = K8S / source
        return files

    def test_model_file_is_mounted_from_the_configmap(self):
        name, _, path = self.args["model"].partition("=")
        self.assertEqual(name, "studio")
        path = pathlib.PurePosixPath(path)
        mounts = [m for m in self.container["volumeMounts"] if m["mountPath"] == str(path.parent)]
        self.assertEqual(len(mounts), 1, f"nothing is mounted at {path.parent}")
        self.assertTrue(mounts[0]["readOnly"])
        (volume,) = [v for v in self.pod["volumes"] if v["name"] == mounts[0]["name"]]
        source = self.model_files().get((volume["configMap"]["name"], path.name))
        self.assertIsNotNone(source, f"no ConfigMap key {path.name} for --model")
        self.assertTrue(source.is_file(), source)

    def test_server_starts_with_the_deployment_arguments(self):
        args = dict(self.args)
        port = free_port()
        args["listen"] = f"127.0.0.1:{port}"
        # The model file from the repository in place of the ConfigMap's
        # mount.
        model_name, _, mounted = args["model"].partition("=")
        (model_file,) = [p for (_, key), p in self.model_files().items()
                         if key == pathlib.PurePosixPath(mounted).name]
        args["model"] = f"{model_name}={model_file}"
        server = subprocess.Popen([SERVER] + [f"--{k}={v}" for k, v in args.items()],
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            healthy = None
            deadline = time.monotonic() + 20
            while time.monotonic() < deadline and server.poll() is None:
                health = subprocess.run([CLI, "health", f"--target=127.0.0.1:{port}"],
                                        capture_output=True, text=True, timeout=15)
                if health.returncode == 0:
                    healthy = health
                    break
                time.sleep(0.1)
            self.assertIsNone(server.poll(), "the server exited with the Deployment's arguments")
            self.assertIsNotNone(healthy, "the server did not turn healthy in 20 s")
            self.assertIn("SERVING", healthy.stdout)
            models = subprocess.run([CLI, "models", f"--target=127.0.0.1:{port}"],
                                    capture_output=True, text=True, timeout=15)
            self.assertEqual(models.returncode, 0, models.stderr)
            digest = hashlib.sha256(model_file.read_bytes()).hexdigest()
            self.assertIn(f"\n{model_name}\t{digest}\t", models.stdout)
            server.send_signal(signal.SIGTERM)
            grace = parse_duration(args["shutdown_grace"])
            self.assertEqual(server.wait(timeout=grace + 10), 0)
        finally:
            if server.poll() is None:
                server.kill()
            output = server.communicate()[0]
        self.assertIn(str(port), output, "the start-up line names the address")


class HelpersTest(unittest.TestCase):
    def test_parse_duration(self):
        self.assertEqual(parse_duration("10s"), 10.0)
        self.assertEqual(parse_duration("1m30s"), 90.0)
        self.assertEqual(parse_duration("250ms"), 0.25)
        self.assertEqual(parse_duration("0"), 0.0)
        self.assertEqual(parse_duration("inf"), float("inf"))
        for bad in ("", "10", "s", "10 s", "1x"):
            with self.assertRaises(ValueError):
                parse_duration(bad)

    def test_parse_quantity(self):
        self.assertEqual(parse_quantity("250m"), 0.25)
        self.assertEqual(parse_quantity("1"), 1.0)
        self.assertEqual(parse_quantity("64Mi"), 64 * 2**20)


if __name__ == "__main__":
    unittest.main(verbosity=2)
