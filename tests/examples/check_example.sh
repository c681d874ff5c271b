#!/usr/bin/env bash
# Runs one example of examples/ end to end and checks what it writes (ctest, tests/examples):
#   check_example.sh EXAMPLE_DIR BIN_DIR OUT_DIR PNG CHECK...
# where each CHECK is either
#   QUANTITY MAX     every "summary QUANTITY jointN ... percent=P" line of OUT_DIR/summary.txt has
#                    0 < P < MAX (and there is at least one), or
#   rise MIN MAX     every "summary step ... rise=R" line has MIN < R < MAX (and there is one).
# The PNG must exist and start with the PNG signature.
set -euo pipefail
example=$1 bin=$2 out=$3 png=$4
shift 4
rm -rf "$out"
WG2_BIN="$bin" "$example/run.sh" "$out" > /dev/null
if [ ! -s "$out/$png" ]; then
  echo "FAIL: $out/$png was not written" >&2
  exit 1
fi
signature=$(head -c 8 "$out/$png" | od -An -tx1 | tr -d ' \n')
if [ "$signature" != "89504e470d0a1a0a" ]; then
  echo "FAIL: $out/$png is not a PNG (signature $signature)" >&2
  exit 1
fi
status=0
while [ $# -gt 0 ]; do
  if [ "$1" = rise ]; then
    awk -v lo="$2" -v hi="$3" '
      $1 == "summary" && $2 == "step" { n++; for (i = 3; i <= NF; i++) if ($i ~ /^rise=/) { r = substr($i, 6) + 0;
        if (!(r > lo && r < hi)) { bad = 1; print "FAIL: rise time out of (" lo ", " hi "): " $0 } } }
      END { if (n == 0) { print "FAIL: no step lines"; exit 1 } exit bad }' "$out/summary.txt" || status=1
    shift 3
  else
    awk -v q="$1" -v max="$2" '
      $1 == "summary" && $2 == q { n++; p = substr($NF, 9) + 0;
        if (!(p > 0 && p < max)) { bad = 1; print "FAIL: " q " above " max "%: " $0 } else print "ok: " $0 }
      END { if (n == 0) { print "FAIL: no summary lines for " q; exit 1 } exit bad }' "$out/summary.txt" || status=1
    shift 2
  fi
done
exit $status
