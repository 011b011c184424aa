#!/usr/bin/env bash
# End-to-end autosave and crash recovery in the real editor window.
#
# Starts `blossom` under Xvfb with software Vulkan (lavapipe), makes a real edit with a real
# mouse click (xdotool: a new control point in the domain view), waits for autosave to write
# the recovery file, kills the editor with SIGKILL, starts it again, accepts the recovery
# offer with a real key press (Enter) and checks that the restored document carries the edit.
#
# The click goes to a fixed place in the domain view of the default scene in a 1280×800
# window (CLICK_X, CLICK_Y below: domain point ≈ (0.9, 0.1), away from the default curve's
# points and legs). If the editor's layout changes, the click may miss: the script then fails
# saying so, and leaves a screenshot (PNG) of the window in $BLOSSOM_E2E_ARTIFACTS (default:
# the work folder, kept on failure).
#
# Usage: tests/e2e/autosave_recovery.sh [path/to/blossom]   (default target/debug/blossom)
# Needs: Xvfb, xdotool, python3, mesa-vulkan-drivers; xwd (x11-apps) for the screenshot on
# failure. About 25 s.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../.."

bin=${1:-target/debug/blossom}
CLICK_X=${CLICK_X:-733}
CLICK_Y=${CLICK_Y:-562}

fail() {
  echo "e2e recovery: FAILED: $*" >&2
  shot "failure" || true
  echo "e2e recovery: the editor's log:" >&2
  cat "$work/editor.log" >&2 2>/dev/null || true
  echo "e2e recovery: work folder kept at $work" >&2
  keep=1
  exit 1
}
step() { echo "e2e recovery: $*"; }

for tool in Xvfb xdotool python3; do
  command -v "$tool" >/dev/null || { echo "e2e recovery: $tool is missing" >&2; exit 1; }
done
[[ -x $bin ]] || { echo "e2e recovery: $bin is not built" >&2; exit 1; }
icd=$(ls /usr/share/vulkan/icd.d/lvp_icd.*.json 2>/dev/null | head -n 1 || true)
[[ -n $icd ]] || { echo "e2e recovery: lavapipe's ICD is missing (mesa-vulkan-drivers)" >&2; exit 1; }

work=$(mktemp -d /tmp/blossom-e2e.XXXXXX)
keep=0
xvfb_pid=''
app_pid=''
cleanup() {
  if [[ -n $app_pid ]]; then
    kill -9 "$app_pid" 2>/dev/null || true
    wait "$app_pid" 2>/dev/null || true
  fi
  [[ -n $xvfb_pid ]] && kill "$xvfb_pid" 2>/dev/null || true
  if [[ $keep == 0 ]]; then rm -rf "$work"; fi
}
trap cleanup EXIT
mkdir -p "$work/state" "$work/home" "$work/runtime"
chmod 700 "$work/runtime"
recovery="$work/state/blossom/recovery.json"
artifacts=${BLOSSOM_E2E_ARTIFACTS:-$work}

# A screenshot of the whole screen as PNG (xwd, converted without ImageMagick).
shot() {
  [[ -n ${DISPLAY:-} ]] && command -v xwd >/dev/null || return 0
  xwd -root -silent >"$work/screen.xwd" 2>/dev/null || return 0
  mkdir -p "$artifacts"
  python3 - "$work/screen.xwd" "$artifacts/e2e-$1.png" <<'EOF'
import struct, sys, zlib
d = open(sys.argv[1], "rb").read()
h = struct.unpack(">25I", d[:100])
size, w, ht, bpl, ncolors = h[0], h[4], h[5], h[12], h[19]
off = size + ncolors * 12
rows = []
for y in range(ht):
    r = d[off + y * bpl: off + y * bpl + 4 * w]
    px = bytearray(3 * w)
    px[0::3], px[1::3], px[2::3] = r[2::4], r[1::4], r[0::4]
    rows.append(b"\0" + bytes(px))
def chunk(t, b):
    return struct.pack(">I", len(b)) + t + b + struct.pack(">I", zlib.crc32(t + b))
open(sys.argv[2], "wb").write(b"\x89PNG\r\n\x1a\n"
    + chunk(b"IHDR", struct.pack(">IIBBBBB", w, ht, 8, 2, 0, 0, 0))
    + chunk(b"IDAT", zlib.compress(b"".join(rows))) + chunk(b"IEND", b""))
EOF
  echo "e2e recovery: screenshot $artifacts/e2e-$1.png" >&2
}

# --- a private X server -----------------------------------------------------------------
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3>"$work/display" >"$work/xvfb.log" 2>&1 &
xvfb_pid=$!
for _ in $(seq 50); do [[ -s $work/display ]] && break; sleep 0.1; done
[[ -s $work/display ]] || fail "Xvfb did not start: $(cat "$work/xvfb.log")"
export DISPLAY=":$(tr -d '[:space:]' <"$work/display")"
step "Xvfb on $DISPLAY"

start_editor() {
  env -u WAYLAND_DISPLAY HOME="$work/home" XDG_RUNTIME_DIR="$work/runtime" \
    XDG_STATE_HOME="$work/state" BLOSSOM_AUTOSAVE_SECS=1 RUST_BACKTRACE=1 \
    WGPU_BACKEND=vulkan VK_ICD_FILENAMES="$icd" VK_DRIVER_FILES="$icd" \
    "$bin" >>"$work/editor.log" 2>&1 &
  app_pid=$!
  # The first frame sets the title "Blossom — <scene>": the editor (and its recovery check)
  # is then up.
  for _ in $(seq 600); do
    kill -0 "$app_pid" 2>/dev/null || fail "the editor exited early"
    # (xdotool's regex does not match the UTF-8 dash: compare the title in bash.)
    win=$(xdotool search --name '^Blossom' 2>/dev/null | head -n 1 || true)
    [[ -n $win && $(xdotool getwindowname "$win" 2>/dev/null) == 'Blossom — '* ]] && break
    win=
    sleep 0.1
  done
  [[ -n $win ]] || fail "no editor window after 60 s"
  sleep 1 # a few more frames
}
title() { xdotool getwindowname "$win" 2>/dev/null || true; }
wait_for() { # wait_for SECONDS COMMAND...: poll COMMAND every 0.2 s
  local n=$(($1 * 5))
  shift
  for _ in $(seq "$n"); do "$@" && return 0; sleep 0.2; done
  return 1
}
dirty() { [[ $(title) == *' •' ]]; }
points_of() { # the control points of the first domain curve in a document file
  python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1]))["curves"][0]["object"]["points"]))' "$1"
}

# --- 1. edit, autosave --------------------------------------------------------------------
start_editor
step "editor up: window $win, title \"$(title)\""
[[ ! -e $recovery ]] || fail "a recovery file exists before any edit"
dirty && fail "the fresh default scene is marked unsaved"
xdotool mousemove --sync "$CLICK_X" "$CLICK_Y" click 1
wait_for 10 dirty || fail "the click at ($CLICK_X, $CLICK_Y) did not edit the document \
(title \"$(title)\"): has the editor's layout changed? See the screenshot."
step "edited: title \"$(title)\""
wait_for 15 test -s "$recovery" || fail "autosave wrote no recovery file within 15 s"
sleep 0.5 # the write is atomic (rename), but let a second autosave settle
before=$(points_of "$recovery")
python3 - "$before" <<'EOF' || fail "the recovery file does not hold the edit: $before"
import json, sys
p = json.loads(sys.argv[1])
assert len(p) == 5, p                      # the default cubic has 4 points
x, y = float(p[-1][0]), float(p[-1][1])
assert 0.8 < x < 1.0 and 0.0 < y < 0.2, p  # where the click was
EOF
step "autosaved: curve points $before"

# --- 2. crash -----------------------------------------------------------------------------
kill -9 "$app_pid"
wait "$app_pid" 2>/dev/null || true
app_pid=''
[[ -s $recovery ]] || fail "the recovery file vanished with the crash"
step "killed with SIGKILL; recovery file kept"

# --- 3. restart, accept the offer ----------------------------------------------------------
cp "$recovery" "$work/recovery-before-restart.json"
start_editor
dirty && fail "the restarted editor restored the document without asking"
# The editor has read the recovery file at start-up. Remove it: after "Recover" the restored
# (unsaved) document is autosaved again, so the file coming back proves the offer was
# accepted, and its content is what the editor now holds.
rm -f "$recovery"
# No window manager runs: give the window the keyboard focus, then press a real key (XTest).
xdotool mousemove --sync 640 400
xdotool windowfocus --sync "$win" 2>/dev/null || xdotool windowfocus "$win"
sleep 0.3
xdotool key Return
wait_for 10 dirty || fail "Enter did not accept the recovery offer (title \"$(title)\")"
wait_for 15 test -s "$recovery" || fail "the recovered document was not autosaved again"
sleep 0.5
after=$(points_of "$recovery")
[[ $after == "$before" ]] || fail "restored curve points $after differ from the autosaved $before"
step "recovered: title \"$(title)\", curve points $after"
shot "recovered" >/dev/null 2>&1 || true
if grep -q panicked "$work/editor.log"; then fail "the editor panicked"; fi
echo "e2e recovery: passed (edit → autosave → kill -9 → restart → Enter → edit restored)"
