# Shared by the scripts and the test scripts (sourced, not run): packages, meson setup, progress.

# Debian packages the project needs (../shared/NOTES.md lists why each).
IDRA_PACKAGES=(
  meson ninja-build pkg-config gcc g++ python3
  libode-dev libccd-dev libopencv-dev libglib2.0-dev libosmesa6-dev libinih-dev libcmocka-dev
  liblcm-dev liblcm-bin liblcm-java
  gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-aarch64-linux-gnu qemu-user qemu-system-arm
  clang python3-matplotlib iproute2 util-linux
  xvfb x11-apps xdotool graphviz default-jdk
)

# Installs whatever of IDRA_PACKAGES is missing: apt-get as root, sudo otherwise.
ensure_packages() {
  local missing=() p
  for p in "${IDRA_PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  # The sanitizer/libFuzzer runtime is versioned with clang.
  if command -v clang >/dev/null; then
    local major; major=$(clang -dumpversion | cut -d. -f1)
    dpkg-query -W -f='${Status}' "libclang-rt-$major-dev" 2>/dev/null | grep -q 'install ok installed' ||
      missing+=("libclang-rt-$major-dev")
  fi
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  echo "installing Debian packages: ${missing[*]}"
  $sudo apt-get update -q >/dev/null
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "${missing[@]}" >/dev/null
  # clang may have just arrived: its runtime now.
  if command -v clang >/dev/null; then
    local major; major=$(clang -dumpversion | cut -d. -f1)
    dpkg-query -W -f='${Status}' "libclang-rt-$major-dev" 2>/dev/null | grep -q 'install ok installed' ||
      DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q "libclang-rt-$major-dev" >/dev/null
  fi
}

# meson setup DIR ARGS..., or reconfigure DIR if it exists already.
meson_configure() {
  local dir=$1; shift
  if [ -f "$dir/build.ninja" ]; then
    meson setup --reconfigure "$dir" "$@" >/dev/null
  else
    meson setup "$dir" "$@" >/dev/null
  fi
}

# stop_logger REPORT LOG LAST PID: stops lcm-logger PID (SIGINT) once LOG holds
# the status of step LAST (LAST empty: no wait), waiting at most 10 s: the
# logger can still have messages queued, and loses them at SIGINT (NOTES.md).
# REPORT is idra-report, whose `count` gives a channel's last seq.
stop_logger() {
  local report=$1 log=$2 last=$3 pid=$4 seen _
  if [ -n "$last" ]; then
    for _ in $(seq 1 100); do
      seen=$("$report" count "$log" IDRA_STATUS 2>/dev/null | awk '{print $2}')
      [ "${seen:--1}" -ge "$last" ] && break
      sleep 0.1
    done
  fi
  sleep 0.3
  kill -INT "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

# progress_start LABEL DIR: on a terminal, redraws one line every second:
# LABEL, the newest log in DIR (the stage: core_train, run_run, ...), the
# last training percentage idra-core wrote there and the elapsed time.
# Nothing otherwise (plain lines come from the callers). progress_stop ends it.
progress_start() {
  [ -t 1 ] || return 0
  local label=$1 dir=$2
  (
    t0=$SECONDS
    while sleep 1; do
      log=$(ls -t "$dir"/*.log 2>/dev/null | head -1)
      pct=$([ -n "$log" ] && grep -o '\(motor \)\?training [0-9]*%' "$log" 2>/dev/null | tail -1)
      printf '\r\033[K%s %s %s %d:%02d' "$label" "$(basename "${log:-starting}" .log)" "$pct" \
        $(((SECONDS - t0) / 60)) $(((SECONDS - t0) % 60))
    done
  ) &
  progress_pid=$!
}
progress_stop() {
  [ -n "${progress_pid:-}" ] || return 0
  kill "$progress_pid" 2>/dev/null; wait "$progress_pid" 2>/dev/null
  progress_pid=
  printf '\r\033[K'
}

# elapsed T0: minutes:seconds since T0 (seconds since the epoch).
elapsed() { local d=$(($(date +%s) - $1)); printf '%d:%02d' $((d / 60)) $((d % 60)); }

