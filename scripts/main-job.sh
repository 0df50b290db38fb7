#!/usr/bin/env bash
# The main job from a fresh checkout: installs what is missing, builds,
# starts headeye-server on a free loopback port, asks it for the paper's
# figure 9 case (55 degrees, shown 2.0 s, 60 fps) in both modes with the
# headeye CLI, writes the clips under out/, and stops the server.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
mkdir -p out
# The build directory scripts/build.sh used (BUILD_DIR overrides both).
bin=${BUILD_DIR:-build}
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$bin/server/headeye-server" --listen "127.0.0.1:$port" &
server=$!
trap 'kill -TERM "$server" 2>/dev/null; wait "$server" 2>/dev/null || true' EXIT
for _ in $(seq 50); do
  "$bin/client/headeye" health --target "127.0.0.1:$port" >/dev/null 2>&1 && break
  sleep 0.1
done
for mode in gaze_locked paper; do
  "$bin/client/headeye" synth --target "127.0.0.1:$port" --angle 55 --display-time 2.0 \
    --fps 60 --mode "$mode" --out "out/gaze_55deg_2s_$mode.csv"
  echo "wrote out/gaze_55deg_2s_$mode.csv ($(($(wc -l <"out/gaze_55deg_2s_$mode.csv") - 1)) frames)"
done
"$bin/client/headeye" plan --target "127.0.0.1:$port" --angle 55 --display-time 2.0 --fps 60 \
  --mode paper >out/plan_55deg_2s_paper.json
echo "wrote out/plan_55deg_2s_paper.json"
