# Shared by the shell tests of the commands (tests/drivers/*.sh), sourced with the test's arguments:
#   . command_checks.sh BIN_DIR WORK_DIR
# sets $bin to BIN_DIR, starts in WORK_DIR made afresh, and defines
#   fail MESSAGE        exit 1 with MESSAGE on stderr, after the files named in $show_on_failure
#                       (the test's own logs, set before sourcing);
#   expect CODE CMD...  run CMD with stdout in out.txt and stderr in err.txt; fail, showing both,
#                       unless it exits with CODE;
#   refuse TEXT CMD...  expect 1 from CMD within 30 s (a hang fails instead of blocking the test),
#                       and TEXT (the option or file and the reason) on its stderr.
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
refuse() {  # refuse TEXT command...
  local text=$1; shift
  timeout 30 "$@" > out.txt 2> err.txt
  local got=$?
  [ "$got" -eq 1 ] || { cat out.txt err.txt >&2; fail "exit $got (expected 1$([ "$got" -eq 124 ] && echo ', timed out')): $*"; }
  grep -qF -- "$text" err.txt || { cat err.txt >&2; fail "'$text' not on stderr: $*"; }
}
