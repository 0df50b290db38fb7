#!/usr/bin/env bash
# Installs what headeye needs on a Debian 12 machine, and says what it
# installs. Idempotent: packages already there are skipped (and apt is not
# run at all when nothing is missing, so no root is needed then).
#
#   scripts/setup.sh main   the server and the CLI only (the main job):
#                           compiler, CMake, abseil, gRPC, protobuf, spdlog,
#                           tinygltf; no test, image or npm tools
#   scripts/setup.sh        everything: the above plus the test, benchmark,
#                           plot, calibration, fuzzing and image tools,
#                           chromium for the page's browser tests, and the
#                           pinned npm tools under tools/
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-all}
case "$profile" in main | all) ;; *)
  echo "setup.sh: unknown profile '$profile' (expected main or all)" >&2
  exit 2
  ;;
esac

# Build of the server and the CLI: compiler, CMake, abseil, gRPC
# (libgrpc++-dev does not pull in the protoc plugin or libprotobuf-dev, and
# gRPC's CMake config fails without the plugin, so both are named), spdlog,
# fmt, and the CLI's exporters: tinygltf (header-only, on nlohmann json).
# Model files: OpenSSL's libcrypto (libgrpc-dev pulls it in too) gives the
# SHA-256 of model files.
main_packages=(
  build-essential cmake ninja-build pkg-config ca-certificates
  libabsl-dev libgrpc++-dev libgrpc-dev protobuf-compiler protobuf-compiler-grpc
  libprotobuf-dev libspdlog-dev libfmt-dev
  libtinygltf-dev nlohmann-json3-dev libssl-dev
  python3
  # headeye-server's Prometheus endpoint (--metrics_listen) is civetweb.
  libcivetweb-dev
)
# Everything else the tests run: GoogleTest and Google Benchmark; cairo with
# a font for the plots and calibration's figure 6; Ceres on Eigen, which
# fits the paper's equation (4) by nonlinear least squares in calibration; Python gRPC for the independent client, YAML for the
# manifests; Node for the npm tools; git for the fresh-clone checks;
# buildah, podman and debootstrap for the image.
test_packages=(
  git libgtest-dev libgmock-dev libbenchmark-dev
  libcairo2-dev fonts-dejavu-core libceres-dev libeigen3-dev
  python3-grpcio python3-protobuf python3-yaml
  nodejs npm
  buildah podman debootstrap
  # The hardening suites: certificates for the TLS tests, the reference
  # Prometheus parser for the metrics test, clang and libFuzzer for
  # scripts/fuzz.sh; clang-format for scripts/check-format.sh.
  openssl python3-prometheus-client clang-14 libclang-rt-14-dev clang-format
  # The C# binding's test (bindings/csharp): the Mono compiler and runtime.
  mono-mcs mono-runtime
  # The hostile-load suites: nginx as the pod's HTTP/2 front, and the
  # rapid-reset tool's HTTP/2 library.
  nginx-light python3-h2
  # headeye view's browser tests: Debian's chromium, headless, driven by
  # puppeteer-core (tools/package.json).
  chromium
)
packages=("${main_packages[@]}")
[ "$profile" = all ] && packages+=("${test_packages[@]}")

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node may come from elsewhere than Debian's package (a preinstalled build);
# any node >= 18 with npm will do.
if command -v node >/dev/null && command -v npm >/dev/null; then
  missing=("${missing[@]/nodejs}"); missing=("${missing[@]/npm}")
fi
read -r -a missing <<<"${missing[*]}"
if ((${#missing[@]})); then
  echo "setup ($profile): installing with apt: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup ($profile): every package is installed already"
fi

if [ "$profile" = all ]; then
  if [ ! -x tools/node_modules/.bin/buf ] || [ tools/package-lock.json -nt tools/node_modules/.installed ]; then
    echo "setup: installing the pinned npm tools in tools/ (npm ci)"
    (cd tools && npm ci --no-audit --no-fund --loglevel=error)
    touch tools/node_modules/.installed
  fi
fi
