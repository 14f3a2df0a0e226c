#!/usr/bin/env bash
# Fails (exit 1) when a C++ file does not follow .clang-format; `--fix` formats them instead.
# Part of README command 2 (scripts/test.sh), so CI refuses unformatted code.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v clang-format >/dev/null; then
  echo "lucent check-format: installing clang-format"
  if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q clang-format
fi

if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  # Untracked files too, so --fix formats a new file before its first commit.
  mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.h' '*.cpp')
else
  mapfile -t files < <(find apps bench examples include internal src tests -name '*.h' -o -name '*.cpp')
fi

if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${files[@]}"
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run --Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if ((${#bad[@]})); then
  echo "lucent check-format: ${#bad[@]} file(s) do not follow .clang-format (run bash scripts/check-format.sh --fix):"
  printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "lucent check-format: ${#files[@]} files follow .clang-format"
