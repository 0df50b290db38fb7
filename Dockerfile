# headeye: the gRPC server (headeye-server) and the CLI (headeye) in one
# small image. Two stages: the build stage compiles the two binaries with
# Debian's -dev packages; the runtime stage has only the shared libraries they
# load (listed by deploy/runtime-packages.sh from the binaries themselves), the
# binaries and a non-root user.
#
#   buildah bud -t headeye .          (or: docker build -t headeye .)
#   podman run -p 50051:50051 headeye [--listen ADDR] [server flags...]
#
# deploy/test-image.sh builds this file and serves from the image; see
# docs/deploy.md.

FROM debian:bookworm AS build
# Marks every layer of this file's builds, so that deploy/test-image.sh can
# prune its own stale build cache and nothing else.
LABEL io.headeye.stage="build"

# The packages the server and the CLI build with (scripts/setup.sh installs
# these and the test tools for a developer's machine): compiler and CMake,
# abseil, gRPC with its protoc plugin and protobuf (Debian's libgrpc++-dev
# pulls in neither), spdlog and fmt, civetweb (the server's metrics
# endpoint), and the CLI's exporters and plot: tinygltf (compiled
# header-only) with nlohmann json, cairo.
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
      g++ cmake ninja-build pkg-config \
      libabsl-dev libgrpc++-dev libgrpc-dev libprotobuf-dev \
      protobuf-compiler protobuf-compiler-grpc \
      libspdlog-dev libfmt-dev libcivetweb-dev \
      libtinygltf-dev nlohmann-json3-dev libcairo2-dev \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin

WORKDIR /src
COPY . .

# Tests and benchmarks stay out (they need GoogleTest and Google Benchmark,
# which the image has no use for). The build tree is removed in the same
# step so that it never becomes part of a cached layer; what the runtime
# stage takes is under /out: the stripped binaries and the list of packages
# that own the libraries they load.
RUN cmake -S . -B /tmp/build -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DHEADEYE_BUILD_TESTS=OFF -DHEADEYE_BUILD_BENCHMARKS=OFF -DHEADEYE_BUILD_PYTHON_STUBS=OFF \
      -DHEADEYE_BUILD_CALIBRATION=OFF >/dev/null \
 && cmake --build /tmp/build -j"$(nproc)" --target headeye-server headeye \
 && install -D -s -m 0755 /tmp/build/server/headeye-server /out/bin/headeye-server \
 && install -D -s -m 0755 /tmp/build/client/headeye /out/bin/headeye \
 && deploy/runtime-packages.sh /out/bin/headeye-server /out/bin/headeye >/out/runtime-packages.txt \
 && echo "runtime packages:" $(cat /out/runtime-packages.txt) \
 && rm -rf /tmp/build

FROM debian:bookworm-slim
LABEL io.headeye.stage="runtime" \
      org.opencontainers.image.title="headeye" \
      org.opencontainers.image.description="headeye-server (gRPC head and eye gaze-shift animation) and the headeye CLI"

COPY --from=build /out/runtime-packages.txt /tmp/runtime-packages.txt
# nginx-light is the pod's front (deploy/nginx/nginx.conf; the Kubernetes
# Deployment runs it as a second container of this image).
RUN echo nginx-light >>/tmp/runtime-packages.txt \
 && apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive xargs -a /tmp/runtime-packages.txt \
      apt-get install -y -qq --no-install-recommends \
 && apt-get clean \
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/log/apt /var/log/dpkg.log \
      /tmp/runtime-packages.txt

# A fixed numeric UID/GID so that Kubernetes' runAsNonRoot can verify it
# without a passwd lookup (deploy/k8s/deployment.yaml sets the same IDs).
RUN groupadd --system --gid 10001 headeye \
 && useradd --system --uid 10001 --gid 10001 --no-create-home \
      --home-dir /nonexistent --shell /usr/sbin/nologin headeye

COPY --from=build /out/bin/ /usr/local/bin/
COPY deploy/nginx/nginx.conf /etc/headeye/nginx.conf

USER 10001:10001
EXPOSE 50051
# For Docker and Compose (Kubernetes uses its own gRPC probes and ignores
# this); it asks the standard health service on the default port, so a
# container started with another --listen port needs its own check.
HEALTHCHECK --interval=10s --timeout=3s --start-period=5s --retries=3 \
  CMD ["/usr/local/bin/headeye", "health", "--target=127.0.0.1:50051", "--deadline=2s"]
ENTRYPOINT ["/usr/local/bin/headeye-server"]
CMD ["--listen=0.0.0.0:50051"]
