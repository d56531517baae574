#!/usr/bin/env bash
# nasmc's install space, used the way another package and a user would use
# it, with nothing of the devel space or the source tree in the environment:
#  1. `catkin_make install` of the built workspace ($NASMC_WS, into its
#     install prefix, $NASMC_WS/install, emptied first and removed at the
#     end: the workspace lies inside the package, where rosrun looks too,
#     and would then find two copies of each program);
#  2. a scratch workspace with test/install/nasmc_install_check, which finds
#     nasmc with find_package(catkin REQUIRED COMPONENTS nasmc), links
#     ${catkin_LIBRARIES} and steps the NA-SMC on a scenario of the
#     installed config; NASMC_CONFIG_DIR still overrides that folder;
#  3. the installed nasmc_sim's default config is the installed one, it runs
#     through rosrun, and the installed nasmc-plot reads its CSV;
#  4. `roslaunch nasmc sim.launch fast:=true` from the install space: the
#     nodes run from the install prefix and the controller tracks
#     (test/install/check_sim_launch.py).
# Prints "ok CHECK ..." or "FAIL CHECK: why" for each check, then
# "install space: N passed, N failed"; exits 0 only when all passed.
# Usage: test/install/test_install_space.sh   (after nasmc_build; about 30 s)
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/../../scripts/common.sh"

work="$NASMC_WS/install-check"
passed=0
failed=0
ok() {
  echo "ok $*"
  passed=$((passed + 1))
}
fail() {
  echo "FAIL $*"
  failed=$((failed + 1))
}
finish() {
  echo "install space: $passed passed, $failed failed (logs in $work)"
  [ "$failed" = 0 ] && [ "$passed" -gt 0 ]
  exit
}

if [ ! -f "$NASMC_WS/build/CMakeCache.txt" ]; then
  fail "install: $NASMC_WS is not built (scripts/common.sh: nasmc_build)"
  finish
fi
prefix=$(sed -n 's/^CMAKE_INSTALL_PREFIX:[A-Z]*=//p' "$NASMC_WS/build/CMakeCache.txt")
# The prefix is emptied below: only the workspace's own.
if [ "$prefix" != "$NASMC_WS/install" ]; then
  fail "install: the workspace installs into '$prefix', not $NASMC_WS/install (nasmc_build configures the default again)"
  finish
fi
rm -rf "$prefix" "$work"
mkdir -p "$work"
trap 'rm -rf "$prefix"' EXIT

# 1. The install space.
if (
  nasmc_source_underlay
  cd "$NASMC_WS" && timeout 900 catkin_make install -j"$NASMC_JOBS"
) >"$work/install.log" 2>&1 && [ -f "$prefix/setup.bash" ]; then
  ok "install: catkin_make install into $prefix"
else
  fail "install: catkin_make install failed (tail of $work/install.log:)"
  tail -n 30 "$work/install.log" | sed 's/^/  /'
  finish
fi

# Runs a command with only the install space (and the workspaces it
# overlays) sourced, in an otherwise empty environment: a script, so that
# setsid can run it too.
run_installed="$work/run-installed"
{
  echo '#!/bin/bash'
  printf 'prefix=%q work=%q\n' "$prefix" "$work"
  cat <<'SCRIPT'
exec env -i HOME="$HOME" PATH=/usr/local/bin:/usr/bin:/bin LANG=C.UTF-8 \
  ROS_HOME="$work/ros_home" ROS_LOG_DIR="$work/ros_log" \
  ROS_MASTER_URI="${INSTALL_MASTER_URI:-http://127.0.0.1:11311}" \
  bash -c 'set +u; command=("$@"); set --; source "$0/setup.bash"; exec "${command[@]}"' \
  "$prefix" "$@"
SCRIPT
} >"$run_installed"
chmod +x "$run_installed"
in_install_space() { "$run_installed" "$@"; }

# Nothing of this clone but the install space on the search paths. The
# driver stack's workspace (scripts/install-pioneer-stack), which this
# workspace overlays, is another workspace: its paths may be there.
environment=$(in_install_space bash -c \
  'echo "$CMAKE_PREFIX_PATH:$ROS_PACKAGE_PATH:$LD_LIBRARY_PATH:$PYTHONPATH"')
leaks=$(tr ':' '\n' <<<"$environment" |
  awk -v root="$NASMC_ROOT" -v prefix="$prefix" -v underlay="$NASMC_PIONEER_WS" \
    '($0 == root || index($0, root "/") == 1) && index($0 "/", prefix "/") != 1 &&
     index($0 "/", underlay "/") != 1')
found=$(in_install_space rospack find nasmc 2>&1)
if [ -n "$leaks" ]; then
  fail "environment: the install space's setup.bash brings in $(tr '\n' ' ' <<<"$leaks")"
elif [ "$found" != "$prefix/share/nasmc" ]; then
  fail "environment: rospack finds nasmc in '$found'"
else
  ok "environment: rospack finds nasmc in $found, nothing else of $NASMC_ROOT on the paths"
fi

# 2. A package of another workspace, built against the install space.
mkdir -p "$work/ws/src"
cp -r "$here/nasmc_install_check" "$work/ws/src/"
if (cd "$work/ws" && in_install_space timeout 300 catkin_make \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release) >"$work/ws.log" 2>&1; then
  found=$(sed -n 's/.*nasmc_install_check: nasmc_DIR=//p' "$work/ws.log")
  if [ "$found" = "$prefix/share/nasmc/cmake" ]; then
    ok "find_package: catkin finds nasmc in $found"
  else
    fail "find_package: nasmc_DIR is '$found', not $prefix/share/nasmc/cmake"
  fi
else
  fail "find_package: the scratch workspace does not build (tail of $work/ws.log:)"
  tail -n 30 "$work/ws.log" | sed 's/^/  /'
fi
step="$work/ws/devel/lib/nasmc_install_check/step_controller"
if [ -x "$step" ]; then
  core=$(in_install_space ldd "$step" | sed -n 's/.*libnasmc_core.so => \([^ ]*\).*/\1/p')
  if [ "$core" = "$prefix/lib/libnasmc_core.so" ]; then
    ok "link: step_controller loads $core"
  else
    fail "link: step_controller loads libnasmc_core.so from '$core'"
  fi
  if out=$(in_install_space "$step" 2>&1) &&
     grep -qx "config_dir=$(realpath "$prefix/share/nasmc/config")" <<<"$out"; then
    ok "step: $(tail -n 1 <<<"$out") with $prefix/share/nasmc/config"
  else
    fail "step: step_controller with the installed config:"
    sed 's/^/  /' <<<"$out"
  fi
  if out=$(in_install_space env NASMC_CONFIG_DIR="$NASMC_ROOT/config" "$step" 2>&1) &&
     grep -qx "config_dir=$NASMC_ROOT/config" <<<"$out"; then
    ok "config override: NASMC_CONFIG_DIR=$NASMC_ROOT/config is used"
  else
    fail "config override: NASMC_CONFIG_DIR=$NASMC_ROOT/config ignored:"
    sed 's/^/  /' <<<"$out"
  fi
fi

# 3. The installed simulator: its default config and a closed-loop run.
sim="$prefix/lib/nasmc/nasmc_sim"
if in_install_space "$sim" --help 2>&1 |
   grep -qF "default: $(realpath "$prefix/share/nasmc/config")/nasmc.yaml"; then
  ok "nasmc_sim: its default config is $prefix/share/nasmc/config/nasmc.yaml"
else
  fail "nasmc_sim: its default config is not the installed one: $(in_install_space "$sim" --help 2>&1 | grep -e --config)"
fi
if out=$(in_install_space rosrun nasmc nasmc_sim --controller nasmc --csv "$work/sim.csv" \
  --scenario "$prefix/share/nasmc/config/scenarios/pentagon_nominal.yaml" 2>&1) &&
   grep -q '^nasmc ' <<<"$out"; then
  ok "nasmc_sim: rosrun nasmc nasmc_sim ran: $(grep '^nasmc ' <<<"$out" | tr -s ' ')"
else
  fail "nasmc_sim: rosrun nasmc nasmc_sim failed:"
  sed 's/^/  /' <<<"$out"
fi

# The Python tools, with the module and the LCM types installed beside
# them: nasmc-plot reads the simulator's CSV.
if in_install_space rosrun nasmc nasmc-plot --no-png --dump "$work/plot_dump.tsv" \
     "$work/sim.csv" >"$work/plot.log" 2>&1 &&
   [ "$(wc -l <"$work/plot_dump.tsv")" -gt 1000 ] &&
   in_install_space rosrun nasmc nasmc-amrisim --help >/dev/null 2>&1; then
  ok "scripts: nasmc-plot read $(($(wc -l <"$work/plot_dump.tsv") - 1)) rows of nasmc_sim's CSV; nasmc-amrisim starts"
else
  fail "scripts: nasmc-plot or nasmc-amrisim from the install space (see $work/plot.log)"
fi

# 4. sim.launch from the install space, with its own master on a free port.
port=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export INSTALL_MASTER_URI="http://127.0.0.1:$port"
setsid "$run_installed" roslaunch -p "$port" nasmc sim.launch fast:=true \
  real_time_factor:=10 trigger:=odometry wait_for_command:=1.0 output:=log \
  >"$work/roslaunch.log" 2>&1 &
launch_pid=$!
stop_launch() {
  kill -INT -- "-$launch_pid" 2>/dev/null || return 0
  for _ in $(seq 50); do
    kill -0 "$launch_pid" 2>/dev/null || return 0
    sleep 0.2
  done
  kill -KILL -- "-$launch_pid" 2>/dev/null || true
}
trap 'stop_launch; rm -rf "$prefix"' EXIT
# Within 60 s of wall time: the reference clock at 30 s of simulated time
# takes 3 s at 10x; the rest is roslaunch starting.
checks=$(in_install_space timeout 90 /usr/bin/python3 "$here/check_sim_launch.py" \
  --prefix "$prefix" --from 10 --until 30 --bound 0.05 --wall-timeout 60 2>&1)
checks_status=$?
stop_launch
trap 'rm -rf "$prefix"' EXIT
checks_failed=$failed
while IFS= read -r line; do
  case "$line" in
    ok\ *) ok "${line#ok }" ;;
    FAIL\ *) fail "${line#FAIL }" ;;
    *) echo "  $line" ;;
  esac
done <<<"$checks"
if [ "$checks_status" != 0 ] && [ "$failed" = "$checks_failed" ]; then
  fail "sim.launch: check_sim_launch.py exited with $checks_status"
fi
if [ "$failed" != "$checks_failed" ] || [ "$checks_status" != 0 ]; then
  echo "  tail of $work/roslaunch.log:"
  tail -n 20 "$work/roslaunch.log" | sed 's/^/  /'
fi
finish
