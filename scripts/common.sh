# Shared by the scripts: where the catkin workspace lives and how it builds.
# Source it; it defines NASMC_ROOT, NASMC_WS and nasmc_build.
NASMC_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
NASMC_WS="${NASMC_WS:-$NASMC_ROOT/.ws}"
NASMC_JOBS="${NASMC_JOBS:-$(nproc)}"
# The Pioneer driver stack (scripts/install-pioneer-stack): sources and builds,
# and RosAria's catkin workspace, which nasmc's workspace overlays when present.
NASMC_PIONEER_DIR="${NASMC_PIONEER_DIR:-$NASMC_ROOT/.pioneer}"
NASMC_PIONEER_WS="${NASMC_PIONEER_WS:-$NASMC_ROOT/.ws-pioneer}"

# Sources RosAria's workspace (scripts/install-pioneer-stack), when it is
# there, into the current shell: a build, or a run of the tests, then has
# rosaria among its packages.
nasmc_source_underlay() {
  [ -f "$NASMC_PIONEER_WS/devel/setup.bash" ] || return 0
  local nounset=0
  [[ $- == *u* ]] && nounset=1
  set +u
  # shellcheck disable=SC1091
  source "$NASMC_PIONEER_WS/devel/setup.bash"
  [ "$nounset" = 1 ] && set -u
  return 0
}

# Builds the package (and, with "tests", every test target) in $NASMC_WS.
# Extra arguments after "tests" go to CMake.
nasmc_build() {
  local with_tests="${1:-}"
  shift || true
  mkdir -p "$NASMC_WS/src"
  ln -sfn "$NASMC_ROOT" "$NASMC_WS/src/nasmc"
  local force=()
  if [ -f "$NASMC_PIONEER_WS/devel/setup.bash" ]; then
    # Overlay RosAria's workspace so that rosaria is a package of this one's
    # environment; a workspace configured without it is configured again.
    if [ -f "$NASMC_WS/devel/_setup_util.py" ] &&
       ! grep -qF "$NASMC_PIONEER_WS/devel" "$NASMC_WS/devel/_setup_util.py"; then
      force=(--force-cmake)
    fi
  fi
  (
    nasmc_source_underlay
    cd "$NASMC_WS"
    catkin_make "${force[@]}" -j"$NASMC_JOBS" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DCMAKE_BUILD_TYPE=Release "$@" >"$NASMC_WS/build.log" 2>&1 || {
      tail -n 60 "$NASMC_WS/build.log"
      echo "build failed: full log in $NASMC_WS/build.log" >&2
      exit 1
    }
    if [ "$with_tests" = tests ]; then
      catkin_make -j"$NASMC_JOBS" tests >>"$NASMC_WS/build.log" 2>&1 || {
        tail -n 60 "$NASMC_WS/build.log"
        echo "test build failed: full log in $NASMC_WS/build.log" >&2
        exit 1
      }
    fi
  )
}
