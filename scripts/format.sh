#!/usr/bin/env bash
# clang-format (the committed .clang-format) over every tracked C++ file.
# usage: scripts/format.sh          reformat in place
#        scripts/format.sh --check  list unformatted files and exit 1 if there is any (CI)
set -euo pipefail
cd "$(dirname "$0")/.."
CLANG_FORMAT=${CLANG_FORMAT:-clang-format}
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h')
if [ "${1:-}" != "--check" ]; then
  "$CLANG_FORMAT" -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  "$CLANG_FORMAT" --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "format: ${#bad[@]} file(s) differ from .clang-format ($("$CLANG_FORMAT" --version)):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  echo "format: run scripts/format.sh and commit" >&2
  exit 1
fi
echo "format: ${#files[@]} files match .clang-format"
