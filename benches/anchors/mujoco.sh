#!/usr/bin/env bash
# Side-by-side anchor: MuJoCo's mj_step on dm_control's humanoid against `kdcap bench --json`,
# in the same invocation (same machine, same load). Creates a throw-away venv (removed on
# exit unless KDCAP_ANCHOR_VENV names one to reuse), installs mujoco and dm-control from PyPI,
# runs both and prints both JSON objects and the ratios.
#
# Usage: benches/anchors/mujoco.sh [--quick]     (from the workspace root)
# Env: KDCAP_BIN (default: builds and uses target/release/kdcap), KDCAP_ANCHOR_VENV.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
quick=()
steps=20000
if [[ "${1:-}" == "--quick" ]]; then quick=(--quick); steps=2000; fi

if [[ -n "${KDCAP_ANCHOR_VENV:-}" ]]; then
  venv="$KDCAP_ANCHOR_VENV"
else
  venv="$(mktemp -d)/venv"
  trap 'rm -rf "$(dirname "$venv")"' EXIT
fi
if [[ ! -x "$venv/bin/python" ]]; then
  python3 -m venv "$venv"
fi
"$venv/bin/python" -c "import mujoco, dm_control" 2>/dev/null \
  || "$venv/bin/pip" install --quiet mujoco dm-control

if [[ -z "${KDCAP_BIN:-}" ]]; then
  (cd "$root" && cargo build --release -p kdcap --quiet)
  KDCAP_BIN="${CARGO_TARGET_DIR:-$root/target}/release/kdcap"
fi

ours="$(cd "$root" && "$KDCAP_BIN" bench --json "${quick[@]}")"
theirs="$("$venv/bin/python" -W ignore "$here/mujoco_step.py" --steps "$steps")"
echo "kdcap:  $ours"
echo "mujoco: $theirs"
python3 - "$ours" "$theirs" <<'PY'
import json, sys
ours, theirs = json.loads(sys.argv[1]), json.loads(sys.argv[2])
for key in ("mj_step_standing_us", "mj_step_lying_us"):
    print(f"full_step_us / {key}: {ours['full_step_us']:.2f} / {theirs[key]:.2f} = "
          f"{ours['full_step_us'] / theirs[key]:.2f}")
print(f"physics_step_us / mj_step_standing_us: "
      f"{ours['physics_step_us'] / theirs['mj_step_standing_us']:.2f}")
PY
