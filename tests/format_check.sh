#!/usr/bin/env bash
# Fails when clang-format would change any C++ file of the source tree (tracked by git, or every
# *.cpp/*.hpp under apps, lib and tests when the tree is not a git checkout).
set -euo pipefail
clang_format=$1 root=$2
if [ -z "$clang_format" ] || [ "$clang_format" = "UAVMPC_CLANG_FORMAT-NOTFOUND" ]; then
  echo "clang-format-14 is not installed (apt-get install clang-format-14)" >&2
  exit 1
fi
cd "$root"
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
else
  mapfile -t files < <(find apps lib tests -name '*.cpp' -o -name '*.hpp')
fi
if ! "$clang_format" --dry-run --Werror "${files[@]}" 2>/tmp/uavmpc_format.$$; then
  grep 'warning:\|error:' /tmp/uavmpc_format.$$ | head -n 20 >&2
  echo "$(grep -c 'warning:\|error:' /tmp/uavmpc_format.$$) places to reformat; run: git ls-files '*.cpp' '*.hpp' | xargs $clang_format -i" >&2
  rm -f /tmp/uavmpc_format.$$
  exit 1
fi
rm -f /tmp/uavmpc_format.$$
echo "${#files[@]} files formatted"
