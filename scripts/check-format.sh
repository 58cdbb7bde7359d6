#!/usr/bin/env bash
# Check (default) or apply (--fix) the project's clang-format-14 style to every C++ file.
# Usage: scripts/check-format.sh [CLANG_FORMAT] [--fix]
set -euo pipefail
cd "$(dirname "$0")/.."
tool=${1:-clang-format-14}
mode=${2:---check}
[ "${1:-}" = "--fix" ] && { tool=clang-format-14; mode=--fix; }
files=$(git ls-files '*.h' '*.cc' 2>/dev/null || find include source tests -name '*.h' -o -name '*.cc')
if [ "$mode" = "--fix" ]; then
  $tool -i $files
  echo "formatted $(echo "$files" | wc -w) files"
else
  $tool --dry-run --Werror $files
  echo "format check passed for $(echo "$files" | wc -w) files"
fi
