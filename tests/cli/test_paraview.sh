#!/usr/bin/env bash
# ParaView opens a run (issue 16), checked in a real ParaView: Debian 12's `paraview` 5.11.
#   1. the GUI loads open_in_paraview.pvsm without Python (`paraview --state=...`, the command the
#      README gives) and draws it: its regression-test mode renders the view to a PNG and exits;
#   2. pvbatch runs open_in_paraview.py with ParaView's Python, which conflicts with the build's
#      python3-vtk9 and is therefore unpacked, not installed (setup.sh: PARAVIEW_PYTHON);
# and tests/cli/paraview_picture.py checks both pictures of a short coupled blade run at its last
# frame: particles, substrate faces, build plate and blade in their expected colours.
# Exit 77 (ctest: skipped) where ParaView, Xvfb or ParaView's unpacked Python are missing. Both
# pictures are drawn on one Xvfb the test starts and stops itself.
set -u
pulvis=$1
src=$2
pv_python=$3 # the unpacked python3-paraview: its usr/lib/python3/dist-packages
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for tool in paraview pvbatch Xvfb; do
  command -v $tool >/dev/null || { echo "skipped: $tool not found (./setup.sh --test installs it)"; exit 77; }
done
/usr/bin/python3 -c "import numpy, vtkmodules.vtkIOImage" 2>/dev/null \
  || { echo "skipped: no numpy or VTK for /usr/bin/python3"; exit 77; }
fail=0
"$pulvis" run "$src/tests/scenes/paraview_blade.yaml" --out "$tmp/run" -q || { echo "FAIL: run"; exit 1; }

# One X server for both pictures, on a display number it picks itself (-displayfd): two xvfb-run
# calls in a row race (the first server, killed without a wait, can remove the socket of the second
# one on the same number). -noreset: by default Xvfb regenerates itself when its last client (the
# GUI) disconnects, and a regeneration that fails ends the server; CI saw pvbatch's "bad X server
# connection" right after the GUI had drawn (stops 38 and 39). A server found dead before the
# script is reported with its log and started again, so the script's check still runs.
xvfb=
start_xvfb() {
  rm -f "$tmp/display"
  Xvfb -displayfd 3 -noreset -screen 0 1600x1200x24 -nolisten tcp 3>"$tmp/display" >>"$tmp/xvfb.log" 2>&1 &
  xvfb=$!
  for _ in $(seq 100); do [ -s "$tmp/display" ] && break; sleep 0.1; done
  [ -s "$tmp/display" ] || { echo "FAIL: Xvfb did not start"; cat "$tmp/xvfb.log"; exit 1; }
  export DISPLAY=":$(head -1 "$tmp/display")"
}
trap '[ -n "$xvfb" ] && kill $xvfb 2>/dev/null; wait 2>/dev/null; rm -rf "$tmp"' EXIT
start_xvfb

# 1. The GUI, from another folder (the state names its files by absolute paths).
printf '<?xml version="1.0" ?>\n<pqevents>\n</pqevents>\n' >"$tmp/no_events.xml"
mkdir -p "$tmp/gui" "$tmp/elsewhere"
(cd "$tmp/elsewhere" && timeout 300 paraview --dr \
  --state="$tmp/run/open_in_paraview.pvsm" --test-script="$tmp/no_events.xml" \
  --test-baseline="$tmp/gui/state.png" --test-directory="$tmp/gui" --exit >"$tmp/gui.log" 2>&1)
# The test mode compares with a baseline that does not exist (exit 1) and writes the view's image.
if grep -E "ERR\|" "$tmp/gui.log"; then echo "FAIL: the GUI reported errors loading the state"; fail=1; fi
if [ -s "$tmp/gui/state.png" ]; then
  echo "--- paraview --state=open_in_paraview.pvsm (GUI, no Python)"
  /usr/bin/python3 "$src/tests/cli/paraview_picture.py" "$tmp/run" "$tmp/gui/state.png" || fail=1
else
  echo "FAIL: the GUI drew no picture"; grep -v "^ *[0-9]* *0x" "$tmp/gui.log" | tail -20; fail=1
fi

# 2. The script through ParaView's Python, from the output folder's parent.
if [ -d "$pv_python/paraview" ]; then
  if ! kill -0 $xvfb 2>/dev/null; then
    echo "note: Xvfb ended after the GUI (not a ParaView or Pulvis failure); its log:"
    cat "$tmp/xvfb.log"
    start_xvfb
  fi
  draw_script() {
    (cd "$tmp" && PYTHONPATH="$pv_python" timeout 300 pvbatch \
      run/open_in_paraview.py --screenshot "$tmp/script.png" >"$tmp/script.log" 2>&1)
  }
  draw_script
  if [ ! -s "$tmp/script.png" ] && grep -q "bad X server connection" "$tmp/script.log"; then
    # The X server, not the script: say so, show the server's log, try once on a fresh server.
    echo "note: pvbatch found no X server at $DISPLAY (Xvfb alive: $(kill -0 $xvfb 2>/dev/null && echo yes || echo no)); Xvfb's log:"
    cat "$tmp/xvfb.log"
    kill $xvfb 2>/dev/null; wait $xvfb 2>/dev/null
    start_xvfb
    draw_script
  fi
  if [ -s "$tmp/script.png" ]; then
    echo "--- pvbatch open_in_paraview.py --screenshot (ParaView's Python, unpacked)"
    /usr/bin/python3 "$src/tests/cli/paraview_picture.py" "$tmp/run" "$tmp/script.png" || fail=1
  else
    echo "FAIL: the script drew no picture"; grep -v "^ *[0-9]* *0x" "$tmp/script.log" | tail -20; fail=1
  fi
else
  echo "skipped: the script (ParaView's Python not unpacked at $pv_python)"
  [ $fail = 0 ] && exit 77
fi
# The build's own VTK Python is still there: nothing was installed over it.
/usr/bin/python3 -c "import vtkmodules.vtkCommonCore" || { echo "FAIL: python3-vtk9 gone"; fail=1; }
exit $fail
