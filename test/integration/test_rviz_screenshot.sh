#!/usr/bin/env bash
# test_rviz_screenshot.sh OUT.png [RESULT.xml]
#
# Runs a short mission (300 s at realtime_factor 10) with rviz:=true on a private virtual X
# server (xvfb-run, software GL), takes a screenshot of the whole screen into OUT.png and
# checks that
#   - rviz/mission.rviz is valid YAML,
#   - rviz and viz_markers are still running when the screenshot is taken,
#   - rviz logged no ERROR (an unknown display class, a plugin that fails to load, ...) and
#     viz_markers no ERROR/FATAL or Python traceback,
#   - the launch output has no "no such package media_export" (launch/rviz.launch filters
#     that message of rviz's; it is harmless, but every start printed it),
#   - the PNG is not blank (standard deviation) and its 3D view shows the markers: the blue
#     inset Earth and solar panel, and something that is not the dark background,
#   - the mission frames are drawn: the 3D view has pixels of each frame's own colour (no
#     other marker has it, see viz_markers): the LVLH axes (cyan) and the SUN x and y axes
#     (yellow) at the spacecraft, the ECI axes (violet) of the Earth inset. A colour is
#     matched by its chromaticity (the ratios of r, g, b), which rviz's shading of a surface
#     keeps, so the floors hold with margin: lvlh is the fixed frame, the LVLH triad has the
#     same place on screen in every run; SUN and ECI turn, but of three orthogonal axes at
#     least one is seen broadside. The SUN z arrow has the same yellow while sunlit; the
#     test's mission (t <= 300 s) lies in the eclipse that ends at t ~ 1060 s, where that
#     arrow is dimmed, so only SUN x and y count. (The screenshot of the previous view,
#     without the triads: LVLH 0.00003, ECI 0, SUN 0.005 from its sunlit Sun arrow.)
# Exit status 0 on success, 1 with a message "test_rviz_screenshot: FAIL: ..." otherwise. With
# RESULT.xml it also writes a JUnit result (for catkin_run_tests_target). Every process it
# starts (Xvfb, roslaunch and the nodes) is stopped on exit, also on INT/TERM. Wall time
# about 45 s, at most ~2.5 min on a loaded 2-core machine.
#
# The shot of the README (docs/images/rviz.png, Sun pointing of the default mission) is
# taken with the same checks by
#   RVIZ_SHOT_SIM_TIME_S=3000 RVIZ_SHOT_DURATION_S=3600 RVIZ_SHOT_REALTIME_FACTOR=20 \
#     test/integration/test_rviz_screenshot.sh docs/images/rviz.png
# (the environment variables default to the test's values below).
set -u

OUT=${1:?usage: test_rviz_screenshot.sh OUT.png [RESULT.xml]}
XML=${2:-}
ROOT="$(cd "$(dirname "$(readlink -f "${BASH_SOURCE[0]}")")/../.." && pwd)"
CONFIG="$ROOT/rviz/mission.rviz"
SCREEN=1280x800x24
# simulated mission [s]; long enough that it is still running at the shot
SIM_DURATION_S=${RVIZ_SHOT_DURATION_S:-300}
REALTIME_FACTOR=${RVIZ_SHOT_REALTIME_FACTOR:-10}
# the shot is taken once the monitor reports at least this sim time [s] ...
MIN_SIM_TIME_S=${RVIZ_SHOT_SIM_TIME_S:-90}
MIN_RVIZ_UP_S=15         # ... and rviz has been running at least this long [wall s]
for v in "$SIM_DURATION_S" "$REALTIME_FACTOR" "$MIN_SIM_TIME_S"; do
  [[ "$v" =~ ^[0-9]+$ ]] || { echo "test_rviz_screenshot: RVIZ_SHOT_*: '$v' is not a" \
                                   "whole number" >&2; exit 2; }
done
# wall-clock limit for the two conditions above [s]: 150 s, and more for a later shot (the
# graph with rviz ran 12..20x real time on a loaded 2-core machine; allow 5x)
STARTUP_TIMEOUT_S=$(( 150 + MIN_SIM_TIME_S / 5 ))
MIN_STDDEV=0.08          # whole screenshot, ImageMagick standard deviation [0..1]
MIN_BLUE_FRACTION=0.002  # 3D-view pixels near the inset Earth / panel blue
MIN_CONTENT_FRACTION=0.02  # 3D-view pixels that are not the background colour
# Each mission frame's colour as an ImageMagick -fx test of a pixel's r, g, b (0..1): the
# ratios of scripts/viz_markers' LVLH_CYAN (0, 0.85, 0.95), SUN_YELLOW (1, 0.88, 0.05) and
# ECI_VIOLET (0.7, 0.45, 1), at any brightness above 0.3; and the least share of the 3D view
# [-] each must cover (measured 0.0013..0.0025 in the test's shot, one broadside axis with
# its label ~0.0008)
declare -A FRAME_FX=(
  [LVLH]='b > 0.3 ? (r < 0.25 * b && abs(g / b - 0.895) < 0.08) : 0'
  [SUN]='r > 0.3 ? (abs(g / r - 0.88) < 0.04 && b < 0.12 * r) : 0'
  [ECI]='b > 0.3 ? (abs(r / b - 0.7) < 0.06 && abs(g / b - 0.45) < 0.06) : 0'
)
MIN_FRAME_FRACTION=0.0003

T0=$(date +%s)
TMP="$(mktemp -d -t rviz_screenshot.XXXXXX)"
LAUNCH_PID=""
HOLD_PID=""
XVFB_RUN_PID=""
FAILURE=""

write_junit() {  # write_junit FAILURE_MESSAGE (empty: passed)
  [ -n "$XML" ] || return 0
  mkdir -p "$(dirname "$XML")"
  local t=$(( $(date +%s) - T0 ))
  local msg failures=0
  [ -n "$1" ] && failures=1
  msg=$(printf '%s' "$1" | tr -d '\000-\010\013\014\016-\037' |
        sed -e 's/&/\&amp;/g' -e 's/</\&lt;/g' -e 's/>/\&gt;/g' -e 's/"/\&quot;/g')
  {
    echo '<?xml version="1.0" encoding="UTF-8"?>'
    echo "<testsuite name=\"rviz_screenshot\" tests=\"1\" failures=\"$failures\" errors=\"0\"" \
         "time=\"$t\">"
    echo "  <testcase classname=\"cubesat_adcs.rviz\" name=\"screenshot\" time=\"$t\">"
    [ -n "$1" ] && echo "    <failure message=\"$msg\">$msg</failure>"
    echo '  </testcase>'
    echo '</testsuite>'
  } > "$XML"
}

stop_pid() {  # stop_pid PID SIGNAL GRACE_S: signal, wait up to GRACE_S, then SIGKILL
  local pid=$1 sig=$2 grace=$3 i
  kill -0 "$pid" 2>/dev/null || return 0
  kill "-$sig" "$pid" 2>/dev/null
  for ((i = 0; i < grace * 10; i++)); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -KILL "$pid" 2>/dev/null
}

cleanup() {
  local status=$?
  if [ -n "$LAUNCH_PID" ]; then
    # roslaunch starts every node in a session of its own: remember them before stopping it.
    local nodes
    nodes=$(ps -o pid= --ppid "$LAUNCH_PID" 2>/dev/null)
    stop_pid "$LAUNCH_PID" INT 20
    for pid in $nodes; do stop_pid "$pid" TERM 2; done
  fi
  [ -n "$HOLD_PID" ] && stop_pid "$HOLD_PID" TERM 2  # xvfb-run then stops its Xvfb
  if [ -n "$XVFB_RUN_PID" ]; then
    stop_pid "$XVFB_RUN_PID" TERM 5
    [ -n "${XVFB_PID:-}" ] && stop_pid "$XVFB_PID" TERM 2
  fi
  if [ -n "$FAILURE" ]; then
    echo "test_rviz_screenshot: logs kept in $TMP" >&2
  else
    rm -rf "$TMP"
  fi
  exit "$status"
}
fail() {
  FAILURE="$*"
  echo "test_rviz_screenshot: FAIL: $*" >&2
  write_junit "$*"
  exit 1
}
trap cleanup EXIT
trap 'fail "interrupted (SIGINT)"' INT
trap 'fail "terminated (SIGTERM)"' TERM

for tool in xvfb-run import identify convert rviz roslaunch; do
  command -v "$tool" > /dev/null || fail "$tool not found (apt-get install xvfb imagemagick rviz)"
done
[ -f "$CONFIG" ] || fail "no rviz config $CONFIG"
/usr/bin/python3 -c 'import sys, yaml; yaml.safe_load(open(sys.argv[1]))' "$CONFIG" \
  2> "$TMP/yaml.err" || fail "$CONFIG is not valid YAML: $(tail -n 1 "$TMP/yaml.err")"

set +u  # the catkin setup scripts use unset variables
# shellcheck disable=SC1091
source "$ROOT/scripts/ros_env" --private || fail "cannot source $ROOT/scripts/ros_env"
set -u
export ROS_LOG_DIR="$TMP/ros_log" LIBGL_ALWAYS_SOFTWARE=1

# A virtual X server held open by a sleeping shell that reports its DISPLAY and XAUTHORITY.
# shellcheck disable=SC2016  # expanded by the inner sh
xvfb-run -a -s "-screen 0 $SCREEN" -e "$TMP/xvfb.err" \
  sh -c 'printf "%s %s %s\n" "$DISPLAY" "$XAUTHORITY" "$$" > "$1.part" && mv "$1.part" "$1" &&
         exec sleep 600' sh "$TMP/display" > /dev/null 2>&1 &
XVFB_RUN_PID=$!
for ((i = 0; i < 200; i++)); do
  [ -s "$TMP/display" ] && break
  kill -0 "$XVFB_RUN_PID" 2>/dev/null || fail "xvfb-run exited: $(cat "$TMP/xvfb.err")"
  sleep 0.1
done
[ -s "$TMP/display" ] || fail "Xvfb did not start within 20 s"
read -r DISPLAY XAUTHORITY HOLD_PID < "$TMP/display"
export DISPLAY XAUTHORITY
XVFB_PID=$(tr -dc '0-9' < "/tmp/.X${DISPLAY#:}-lock" 2>/dev/null)

# Paced only to give rviz time to draw: the pacing thread sleeps instead of spinning on the
# clock (mission/pacing_spin_us), leaving the cores to rviz's software renderer.
printf 'mission:\n  pacing_spin_us: 0.0\n' > "$TMP/overrides.yaml"
roslaunch -p "$ADCS_PORT" cubesat_adcs mission.launch rviz:=true overrides:="$TMP/overrides.yaml" \
  duration:="$SIM_DURATION_S" realtime_factor:="$REALTIME_FACTOR" > "$TMP/launch.log" 2>&1 &
LAUNCH_PID=$!

rviz_pid() { pgrep -P "$LAUNCH_PID" -x rviz; }
sim_time() {  # latest "t = X / Y s" progress line of the mission monitor
  grep -o 't = *[0-9.]* /' "$TMP/launch.log" | tail -n 1 | tr -dc '0-9.' | cut -d. -f1
}
RVIZ_PID=""
RVIZ_T0=0
while :; do
  kill -0 "$LAUNCH_PID" 2>/dev/null || fail "roslaunch exited early: $(tail -n 5 "$TMP/launch.log")"
  if [ -z "$RVIZ_PID" ]; then
    RVIZ_PID=$(rviz_pid)
    [ -n "$RVIZ_PID" ] && RVIZ_T0=$(date +%s)
  fi
  t_sim=$(sim_time)
  if [ -n "$RVIZ_PID" ] && [ "${t_sim:-0}" -ge "$MIN_SIM_TIME_S" ] &&
     [ $(( $(date +%s) - RVIZ_T0 )) -ge "$MIN_RVIZ_UP_S" ]; then
    break
  fi
  [ $(( $(date +%s) - T0 )) -lt "$STARTUP_TIMEOUT_S" ] ||
    fail "no rviz and ${MIN_SIM_TIME_S} s of mission within ${STARTUP_TIMEOUT_S} s" \
         "(rviz pid '${RVIZ_PID}', sim t '${t_sim}')"
  sleep 1
done

mkdir -p "$(dirname "$OUT")"
import -window root "$OUT" 2> "$TMP/import.err" || fail "import failed: $(cat "$TMP/import.err")"
kill -0 "$RVIZ_PID" 2>/dev/null || fail "rviz is not running at the screenshot (crashed?)"
pgrep -P "$LAUNCH_PID" -f 'viz_markers' > /dev/null ||
  fail "viz_markers is not running at the screenshot:" \
       "$(tail -n 5 "$ROS_LOG_DIR"/*/viz_markers*.log)"

# rviz: ROS_ERROR lines go to its stdout log, Qt/Ogre messages to stderr (the launch log).
rviz_errors=$(cat "$ROS_LOG_DIR"/*/rviz*.log 2>/dev/null | grep -E 'ERROR|FATAL' | head -n 3)
[ -z "$rviz_errors" ] || fail "rviz logged errors: $rviz_errors"
stderr_errors=$(grep -E '\[ERROR\]|\[FATAL\]' "$TMP/launch.log" |
                grep -i -E 'rviz|plugin|display|config' | head -n 3)
[ -z "$stderr_errors" ] || fail "errors on the launch output: $stderr_errors"
media_export=$(grep -m 1 'no such package media_export' "$TMP/launch.log")
[ -z "$media_export" ] || fail "rviz's media_export message is back on the launch output" \
                               "(launch/rviz.launch filters it): $media_export"
viz_errors=$(cat "$ROS_LOG_DIR"/*/viz_markers*.log 2>/dev/null |
             grep -E 'ERROR|FATAL|Traceback' | head -n 3)
[ -z "$viz_errors" ] || fail "viz_markers logged errors: $viz_errors"

[ -s "$OUT" ] || fail "screenshot $OUT missing or empty"
stddev=$(identify -format '%[fx:standard_deviation]' "$OUT" 2> "$TMP/identify.err") ||
  fail "identify cannot read $OUT: $(cat "$TMP/identify.err")"
awk -v s="$stddev" -v m="$MIN_STDDEV" 'BEGIN {exit !(s >= m)}' ||
  fail "screenshot looks blank: standard deviation $stddev < $MIN_STDDEV"
# The 3D view is right of the Displays panel, between the tool bar and the Time panel.
convert "$OUT" -crop 860x600+380+80 +repage "$TMP/view.png" || fail "cannot crop $OUT"
fraction() {  # fraction COLOUR FUZZ: share of the 3D-view pixels within FUZZ of COLOUR
  # (those turn transparent; painting them white instead would count white text as a match)
  convert "$TMP/view.png" -alpha off -fuzz "$2" -transparent "$1" -alpha extract -negate \
    -format '%[fx:mean]' info:
}
blue=$(fraction 'rgb(40,110,235)' 22%)
background=$(fraction 'rgb(8,10,24)' 6%)
awk -v b="$blue" -v m="$MIN_BLUE_FRACTION" 'BEGIN {exit !(b >= m)}' ||
  fail "no blue Earth/panel in the 3D view (fraction $blue < $MIN_BLUE_FRACTION):" \
       "do the markers on viz/markers arrive?"
awk -v f="$background" -v m="$MIN_CONTENT_FRACTION" 'BEGIN {exit !(1 - f >= m)}' ||
  fail "the 3D view is empty (background fraction $background)"
frames=""
for name in LVLH SUN ECI; do
  f=$(convert "$TMP/view.png" -alpha off -fx "${FRAME_FX[$name]}" -format '%[fx:mean]' info: \
        2> "$TMP/fx.err") || fail "cannot measure the $name colour: $(cat "$TMP/fx.err")"
  awk -v f="$f" -v m="$MIN_FRAME_FRACTION" 'BEGIN {exit !(f >= m)}' ||
    fail "no $name axes in the 3D view (their colour covers $f < $MIN_FRAME_FRACTION):" \
         "does viz_markers draw the frame triads?"
  frames="$frames, $name $f"
done

write_junit ""
echo "test_rviz_screenshot: OK: $OUT (stddev $stddev, blue $blue, background $background$frames," \
     "sim t ${t_sim} s, $(( $(date +%s) - T0 )) s wall)"
