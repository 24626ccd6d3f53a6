#!/usr/bin/env bash
# The static-PIE tool's layout (apps/uavmpc/CMakeLists.txt; docs/performance.md "Whole process"):
# uavmpc needs no shared library, is position-independent (its load address is randomised), and,
# when lld ordered it, the functions apps/uavmpc/link_order.txt names first lie at the start of
# .text in the file's order.
#   link_layout_test.sh UAVMPC LINK_ORDER_FILE ORDERED(0|1)
set -u
uavmpc=$1; order=$2; ordered=$3
fail() { echo "FAIL: $*"; exit 1; }

readelf -d "$uavmpc" | grep -q 'Shared library' && fail "uavmpc needs shared libraries: $(readelf -d "$uavmpc" | grep 'Shared library')"
[[ "$(readelf -h "$uavmpc" | awk '/Type:/ {print $2}')" == DYN ]] || fail "uavmpc is not position-independent"
readelf -lW "$uavmpc" | grep -q INTERP && fail "uavmpc names a dynamic loader"
"$uavmpc" --version | grep -q '^uavmpc ' || fail "uavmpc --version"
# A weak reference to a pthread function that nothing pulled out of libc.a stays null in a static
# link (libgfortran's calls crashed the tool at exit): apps/uavmpc/CMakeLists.txt lists them for -u.
weak=$(nm "$uavmpc" | awk '$1 == "w" && $2 ~ /^pthread_/ {print $2}' | tr '\n' ' ')
[[ -z "$weak" ]] || fail "unresolved weak pthread references (add them to the -u list): $weak"

if [[ "$ordered" == 1 ]]; then
  # The first name of the file that the binary defines within 4 KiB of the start of .text, and the
  # first 300 all within its first 512 KiB (`--version` alone runs 359 functions that fill 330 KiB;
  # unordered, they spread over all 6.5 MB). Not increasing addresses: a name can share a section
  # (a libc.a object) with one placed before it. Up to 6 of the 300 may lie further: lld does not
  # move glibc's IFUNC-selected string functions (strcmp).
  text_start=$(readelf -SW "$uavmpc" | sed -n 's/.*\] \.text  *PROGBITS  *\([0-9a-f]*\) .*/0x\1/p')
  [[ -n "$text_start" ]] || fail "no .text section"
  nm "$uavmpc" | awk '$2 ~ /^[tTwW]$/ { if (!($3 in a)) a[$3] = $1 } END { for (n in a) print n, a[n] }' > "${TMPDIR:-/tmp}/syms.$$"
  result=$(awk -v start="$text_start" '
    function hex(s,   i, c, v) { v = 0; s = tolower(s); sub(/^0x/, "", s)
      for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c }
      return v }
    FNR == NR { addr[$1] = hex($2); next }
    ($1 in addr) && n < 300 { a = addr[$1]; n++
      if (n == 1 && a - hex(start) >= 4096) bad = " first:" $1
      if (a - hex(start) >= 512 * 1024) { far = far " far:" $1; nfar++ }
      }
    END { if (n < 300) print "only " n " of the names found"; else if (bad != "" || nfar > 6) print substr(bad far, 1, 400); else print "ok" }
  ' "${TMPDIR:-/tmp}/syms.$$" "$order")
  rm -f "${TMPDIR:-/tmp}/syms.$$"
  [[ "$result" == ok ]] || fail "link order not in effect: $result"
fi
echo "link layout test passed (ordered=$ordered)"
