#!/usr/bin/env bash
# Formats foothold's C++ sources with clang-format (.clang-format: Google style, 100 columns).
# Usage: scripts/format.sh            # rewrite every tracked .cc and .h file in place
#        scripts/format.sh --check    # change nothing; list the files that differ, exit 1 if any
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
check=0
case "${1:-}" in
  "") ;;
  --check) check=1 ;;
  -h|--help) sed -n '2,4p' "$0"; exit 0 ;;
  *) echo "format.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
esac
command -v clang-format >/dev/null 2>&1 || {
  echo "format.sh: clang-format not found; scripts/setup.sh installs it" >&2
  exit 2
}
cd "$here"
mapfile -t files < <(git ls-files '*.cc' '*.h')
if [ "$check" -eq 0 ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  echo "format.sh: ${#bad[@]} of ${#files[@]} files are not formatted (run scripts/format.sh):" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "format.sh: all ${#files[@]} C++ files formatted"
