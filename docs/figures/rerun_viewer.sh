#!/usr/bin/env bash
# Regenerates docs/figures/rerun_viewer.png: a recording in the real Rerun web viewer, headless
# (Chromium with software WebGL: no GPU, no screen), at the end of its timeline, default blueprint.
#   bash docs/figures/rerun_viewer.sh                 # records `rh1 demo --out runs/demo` first
#   bash docs/figures/rerun_viewer.sh REC.rrd         # any recording
# Needs: apt-get install -y chromium; pip install websockets; ../shared/tools/rerun-screenshot
# (or RERUN_SCREENSHOT=path). WAIT_S (default 90): seconds the viewer gets to load and draw.
set -eu
cd "$(dirname "$(readlink -f "$0")")/../.."
rrd=${1:-}
if [ -z "$rrd" ]; then
  rh1 demo --out runs/demo
  rrd=runs/demo/episode.rrd
fi
out=docs/figures/rerun_viewer.png
"${RERUN_SCREENSHOT:-../shared/tools/rerun-screenshot}" "$rrd" "$out" "${WAIT_S:-90}" 1400x800
size=$(stat -c %s "$out")
echo "$out: $size bytes"
[ "$size" -lt 400000 ] || echo "warning: over 400 kB, keep the README light" >&2
