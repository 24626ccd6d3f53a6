# Shared by the file-based CLI test scripts (workflow_tests.sh, tune_tests.sh): sourced after $tmp is set.
# Counts passes and failures in $pass / $fail; a script ends with `[ "$fail" -eq 0 ]`.
pass=0; fail=0
ok() { pass=$((pass+1)); }
bad() { fail=$((fail+1)); echo "FAIL $*"; }
check() {  # check NAME EXPECTED_RC COMMAND...  (stdout in $tmp/out, stderr in $tmp/err)
  local name=$1 want=$2; shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  if [ "$rc" -eq "$want" ]; then ok; else bad "$name: exit $rc, expected $want"; cat "$tmp/out" "$tmp/err"; fi
}
contains() {  # contains NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then ok; else bad "$1: $2 lacks '$3'"; head -c 2000 "$2"; echo; fi
}
lacks() {  # lacks NAME FILE TEXT
  if grep -qF -- "$3" "$2"; then bad "$1: $2 has '$3'"; else ok; fi
}
csv_col() {  # csv_col FILE COLUMN: the column's values (rows after the header; no quoted commas before it)
  awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == name) c = i; next } { print $c }' "$1"
}
