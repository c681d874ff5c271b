# Shared by the shell tests of the commands (tests/drivers/*.sh), sourced with the test's arguments:
#   . command_checks.sh BIN_DIR WORK_DIR
# sets $bin to BIN_DIR, starts in WORK_DIR made afresh, and defines
#   fail MESSAGE        exit 1 with MESSAGE on stderr, after the files named in $show_on_failure
#                       (the test's own logs, set before sourcing);
#   expect CODE CMD...  run CMD with stdout in out.txt and stderr in err.txt; fail, showing both,
#                       unless it exits with CODE.
bin=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() {
  echo "FAIL: $*" >&2
  local log
  for log in ${show_on_failure:-}; do cat "$log" >&2 2>/dev/null; done
  exit 1
}
expect() {  # expect CODE command...
  local code=$1; shift
  "$@" > out.txt 2> err.txt
  local got=$?
  [ "$got" -eq "$code" ] || { cat out.txt err.txt >&2; fail "exit $got (expected $code): $*"; }
}
