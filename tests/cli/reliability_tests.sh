#!/usr/bin/env bash
# Reliability of the command line (issue 18): outputs never destroy special files or inputs, all
# outputs appear together or not at all, and hostile inputs end in a clear error, never a crash.
#   reliability_tests.sh UAVMPC SOURCE_DIR
set -u
uavmpc=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
. "$src/tests/cli/checks.sh"
fig4=$tmp/s.yaml
cp "$src/configs/paper_fig4.yaml" "$fig4"
cp "$fig4" "$tmp/s.orig"

# --- Outputs -----------------------------------------------------------------------------------
# A FIFO (like /dev/null, a special file) is written in place, never replaced by a regular file.
mkfifo "$tmp/fifo"
cat "$tmp/fifo" >"$tmp/from_fifo" &
reader=$!
check fifo 0 "$uavmpc" run "$fig4" -o "$tmp/fifo"
wait $reader
[ -p "$tmp/fifo" ] && ok || bad "fifo: the FIFO was replaced by a regular file"
check fifo-reference 0 "$uavmpc" run "$fig4" -o "$tmp/regular.csv"
cmp -s "$tmp/from_fifo" "$tmp/regular.csv" && ok || bad "fifo: the reader got other bytes than the regular file"
# A character device: /dev/null, both outputs at once (harmless), stays a device.
check devnull 0 "$uavmpc" run "$fig4" -o /dev/null --summary /dev/null
[ -c /dev/null ] && ok || bad "devnull: /dev/null is no longer a character device"

# An output that is an input is refused (exit 2), also through a symbolic or hard link; the input survives.
check out-is-input 2 "$uavmpc" run "$fig4" -o "$fig4";           contains out-is-input "$tmp/err" "is the input file"
ln -s "$fig4" "$tmp/link.yaml"; ln "$fig4" "$tmp/hard.yaml"
check out-is-input-symlink 2 "$uavmpc" run "$fig4" -o "$tmp/link.yaml"
check out-is-input-hardlink 2 "$uavmpc" run "$fig4" --summary "$tmp/hard.yaml"
check out-is-input-relative 2 bash -c "cd '$tmp' && '$uavmpc' run s.yaml -o ./../$(basename "$tmp")/s.yaml"
cmp -s "$fig4" "$tmp/s.orig" && ok || bad "out-is-input: the scenario was modified"
# A table file the scenario reads is an input too.
mkdir "$tmp/tab"
printf 't,p\n0,0\n1,5\n6,5\n' >"$tmp/tab/ref.csv"
sed 's/^  p: {type: step.*$/  p: {type: table, file: ref.csv, column: p}/' "$src/configs/paper_fig4.yaml" >"$tmp/tab/s.yaml"
grep -q "type: table" "$tmp/tab/s.yaml" && ok || bad "table: the test scenario was not made"
check table-runs 0 "$uavmpc" run "$tmp/tab/s.yaml" -o "$tmp/tab/out.csv"
check out-is-table 2 "$uavmpc" run "$tmp/tab/s.yaml" -o "$tmp/tab/ref.csv"; contains out-is-table "$tmp/err" "ref.csv"
# Two outputs into one file, or both to stdout: refused before the run.
check same-outputs 2 "$uavmpc" run "$fig4" -o "$tmp/a.csv" --summary "$tmp/./a.csv"
check two-stdout 2 "$uavmpc" run "$fig4" -o - --summary -;        contains two-stdout "$tmp/err" "standard output"
[ -e "$tmp/a.csv" ] && bad "same-outputs: a file was written" || ok
# A directory, or a missing directory: exit 4 before the run, no output at all.
mkdir "$tmp/dir"
check out-dir 4 "$uavmpc" run "$fig4" -o "$tmp/dir";              contains out-dir "$tmp/err" "is a directory"
check summary-unwritable 4 "$uavmpc" run "$fig4" -o "$tmp/t.csv" --summary "$tmp/none/s.json"
[ -e "$tmp/t.csv" ] && bad "summary-unwritable: the trace was written although the summary failed" || ok
# Replacing a regular file keeps its permission bits and follows a link to it.
"$uavmpc" run "$fig4" -o "$tmp/keep.csv" >/dev/null 2>&1; chmod 640 "$tmp/keep.csv"; ln -s keep.csv "$tmp/keep-link.csv"
check through-link 0 "$uavmpc" run "$fig4" -o "$tmp/keep-link.csv" --set controller.move_weight=2
[ -L "$tmp/keep-link.csv" ] && ok || bad "through-link: the link was replaced"
[ "$(stat -c %a "$tmp/keep.csv")" = 640 ] && ok || bad "through-link: mode $(stat -c %a "$tmp/keep.csv"), expected 640"
cmp -s "$tmp/keep.csv" "$tmp/regular.csv" && bad "through-link: the target was not rewritten" || ok
ls "$tmp" | grep -q '\.tmp-' && bad "a temporary file was left: $(ls "$tmp")" || ok

echo "reliability: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
