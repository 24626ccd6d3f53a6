#!/usr/bin/env bash
# Issue 17 item 1: `cmake --install` of this build into a temporary prefix, then what a user of the
# package relies on: the tool, the man page (every subcommand documented), the bash completion, and
# a program outside this build (apps/examples/consumer: find_package(uavmpc), uavmpc::uavmpc) that
# closes the loop with the stepping API and reproduces `uavmpc run configs/paper_fig4.yaml` to
# 1e-12; last, `cpack -G DEB` and the package's file list.
# With the Python bindings built (PYTHON: the interpreter), the installed package imports and runs.
# Usage: install_test.sh BUILD_DIR SOURCE_DIR [PYTHON]
set -euo pipefail
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in bin/uavmpc share/man/man1/uavmpc.1 share/bash-completion/completions/uavmpc include/uavmpc/stepper.hpp \
         lib/cmake/uavmpc/uavmpcConfig.cmake lib/cmake/uavmpc/uavmpcConfigVersion.cmake \
         lib/cmake/uavmpc/uavmpcTargets.cmake lib/uavmpc/libuavmpc_api.a share/uavmpc/configs/paper_fig4.yaml; do
  [[ -e "$prefix/$f" ]] || fail "not installed: $f"
done
# Only the API's headers are public: nothing of the layers beneath it.
[[ -z "$(find "$prefix/include" -name '*.hpp' ! -path "*/include/uavmpc/*")" ]] || fail "internal headers installed"
tool="$prefix/bin/uavmpc"
"$tool" --version | grep -q '^uavmpc 0\.' || fail "installed tool: --version"
# A static-PIE tool (UAVMPC_STATIC_PIE) runs tune in the installed uavmpc-tune beside it.
helper="$prefix/bin/uavmpc-tune"
if [[ -e "$helper" ]]; then
  "$tool" tune --help | grep -q -- '--param' || fail "installed tool: tune --help (through uavmpc-tune)"
else
  ! readelf -d "$tool" | grep -q 'Shared library' || fail "a dynamic uavmpc with no uavmpc-tune must tune itself"
  "$tool" tune --help | grep -q -- '--param' || fail "installed tool: tune --help"
fi

# The man page names every subcommand of `uavmpc --help`, and every exit code of its epilogue.
subs=$("$tool" --help | awk '/^Subcommands:/{on=1; next} on && /^  [a-z]/{print $1} on && /^$/{on=0}')
[[ $(wc -w <<< "$subs") -ge 10 ]] || fail "could not read the subcommands: $subs"
for s in $subs; do grep -q "^\.B $s\$" "$prefix/share/man/man1/uavmpc.1" || fail "man page lacks subcommand $s"; done
for code in $("$tool" --help | grep -oE '(^|, )[0-9]+ ' | tr -d ', '); do
  grep -q "^\.B $code\$" "$prefix/share/man/man1/uavmpc.1" || fail "man page lacks exit code $code"
done

# Bash completion: subcommands, then a subcommand's options.
complete_words() {  # WORD... : the completions of the last word
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _uavmpc; printf "%s\n" "${COMPREPLY[@]}"' \
    _ "$prefix/share/bash-completion/completions/uavmpc" "$@"
}
# (captured first: `grep -q` closing the pipe early would SIGPIPE the completion under pipefail)
out=$(complete_words "$tool" r)
grep -qx run <<< "$out" && grep -qx report <<< "$out" || fail "completion: 'uavmpc r' does not offer run and report"
out=$(complete_words "$tool" s)
grep -qx sweep <<< "$out" || fail "completion: 'uavmpc s' does not offer sweep"
out=$(complete_words "$tool" run --s)
grep -qx -- --set <<< "$out" && grep -qx -- --summary <<< "$out" || fail "completion: 'uavmpc run --s' gave: $out"

# A consumer of the installed package.
cmake -S "$src/apps/examples/consumer" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" > "$work/consumer.log" || { cat "$work/consumer.log"; fail "consumer: configure"; }
cmake --build "$work/consumer" >> "$work/consumer.log" || { cat "$work/consumer.log"; fail "consumer: build"; }
cfg="$prefix/share/uavmpc/configs/paper_fig4.yaml"
"$work/consumer/closed_loop" "$cfg" > "$work/api.csv"
"$tool" run "$cfg" -o "$work/run.csv"
# Every column of the example's CSV against the run's column of the same name, row by row.
awk -F, -v tol=1e-12 '
  FNR == 1 { for (i = 1; i <= NF; ++i) col[FILENAME, $i] = i; if (FILENAME == ARGV[1]) { n = NF; for (i = 1; i <= NF; ++i) name[i] = $i }; next }
  FILENAME == ARGV[1] { for (i = 1; i <= n; ++i) a[FNR, i] = $i; rows = FNR; next }
  { for (i = 1; i <= n; ++i) { c = col[ARGV[2], name[i]]; if (!c) { print "run trace lacks " name[i]; bad = 1; exit 1 }
      d = a[FNR, i] - $c; if (d < 0) d = -d; if (d > worst) worst = d } ; runrows = FNR }
  END { if (bad) exit 1; if (runrows != rows || rows < 61) { print "rows: " rows " vs " runrows; exit 1 }
        printf "api vs run: %d rows, max |difference| %.3g\n", rows - 1, worst; exit !(worst <= tol) }
' "$work/api.csv" "$work/run.csv" || fail "the consumer's closed loop differs from uavmpc run"
# Its errors are the tool's: file:line:col: key: message.
printf 'name: x\ncontroler: {}\n' > "$work/bad.yaml"
if "$work/consumer/closed_loop" "$work/bad.yaml" 2> "$work/err.txt"; then fail "consumer accepted a bad scenario"; fi
grep -q "bad.yaml:2:1: controler" "$work/err.txt" || { cat "$work/err.txt"; fail "consumer: error not located"; }

# The installed Python package (lib/python3/dist-packages: Debian's layout).
if [[ -n "${3:-}" ]]; then
  pkg="$prefix/lib/python3/dist-packages"
  [[ -e "$pkg/uavmpc/__init__.py" ]] && ls "$pkg"/uavmpc/_uavmpc*.so > /dev/null || fail "the Python package is not installed"
  (cd "$work" && PYTHONPATH="$pkg" "$3" -c "
import uavmpc, numpy
r = uavmpc.run('$cfg')
assert uavmpc.__file__.startswith('$pkg'), uavmpc.__file__
assert r.data.shape == (61, 8) and abs(r['y_p'][-1] - 5) < 0.01
print('installed Python package:', uavmpc.__version__)") || fail "the installed Python package"
fi

# The Debian package of the same installation.
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/pkg" > "$work/cpack.log") ||
  { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/pkg/uavmpc_*.deb)
dpkg-deb -c "$deb" > "$work/deb.txt"
deb_files="./usr/bin/uavmpc ./usr/include/uavmpc/stepper.hpp ./usr/lib/cmake/uavmpc/uavmpcConfig.cmake ./usr/share/man/man1/uavmpc.1"
[[ ! -e "$helper" ]] || deb_files+=" ./usr/bin/uavmpc-tune"
[[ -z "${3:-}" ]] || deb_files+=" ./usr/lib/python3/dist-packages/uavmpc/__init__.py"
for f in $deb_files; do
  grep -q " $f\$" "$work/deb.txt" || fail "the package lacks $f"
done
dpkg-deb -f "$deb" Package Version Depends
# Depends names the Debian package of every shared library the installed binaries need (their
# NEEDED entries, resolved by ldd, owned per dpkg -S).
depends=$(dpkg-deb -f "$deb" Depends)
elves="$tool"
[[ ! -e "$helper" ]] || elves+=" $helper"
[[ -z "${3:-}" ]] || elves+=" $(ls "$prefix"/lib/python3/dist-packages/uavmpc/_uavmpc*.so)"
for elf in $elves; do
  for needed in $(readelf -d "$elf" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p'); do
    lib=$(ldd "$elf" | awk -v n="$needed" '$1 == n && $3 ~ /^\// {print $3} $1 ~ "/" n "$" {print $1}' | head -1)
    [[ -n "$lib" ]] || fail "$elf: $needed does not resolve"
    real=$(readlink -f "$lib")
    owner=$( (dpkg -S "$lib" 2>/dev/null || dpkg -S "$real" 2>/dev/null || dpkg -S "/usr$lib" 2>/dev/null) | head -1 | cut -d: -f1)
    [[ -n "$owner" ]] || fail "no Debian package owns $lib"
    tr ',' '\n' <<< "$depends" | sed 's/^ *//; s/ .*//' | grep -qxF "$owner" || fail "$elf needs $lib (package $owner), not in Depends: $depends"
  done
done
echo "install test passed"
