# Sourced by nasmc-lcm-logger and nasmc-bag-recorder: the dated name of a log.
#
# nasmc_log_file DIR PREFIX EXT prints DIR/PREFIX-YYYYmmdd-HHMMSS.EXT, with
# -2, -3 ... before .EXT when that name (or EXT.active, rosbag's name while
# recording) is taken. The date is the start of the roslaunch (or rostest)
# that started this script, when one did: the LCM log and the bag of one
# launch then carry the same date even when they start in different seconds.
# Started otherwise, it is now.

nasmc_log_stamp() {
  local parent start
  parent=$(ps -o comm= -p "$PPID" 2>/dev/null || true)
  case "$parent" in
    roslaunch | rostest)
      start=$(ps -o lstart= -p "$PPID" 2>/dev/null || true)
      if [ -n "$start" ] && date -d "$start" +%Y%m%d-%H%M%S 2>/dev/null; then
        return 0
      fi
      ;;
  esac
  date +%Y%m%d-%H%M%S
}

nasmc_log_file() {
  local dir=$1 prefix=$2 ext=$3 stamp file n=2
  stamp=$(nasmc_log_stamp)
  file="$dir/$prefix-$stamp.$ext"
  while [ -e "$file" ] || [ -e "$file.active" ]; do  # a second log in the same second
    file="$dir/$prefix-$stamp-$n.$ext"
    n=$((n + 1))
  done
  printf '%s\n' "$file"
}
