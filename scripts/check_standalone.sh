#!/usr/bin/env bash
# Fails when a tracked file of the repository refers to a sibling folder of the clone
# (`..` followed by `/shared`): a user's clone has nothing beside it, so the maps, the
# independent checker and the suites all live inside the repository (data/maps/MANIFEST.md).
# Binary files count too. Outside a git work tree (a source archive) there is nothing to check.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
git rev-parse --is-inside-work-tree >/dev/null 2>&1 || exit 0
if hits=$(git grep -n -e '\.\./shared' -- . 2>/dev/null); then
  echo "check_standalone: these files refer to a folder outside the repository:" >&2
  printf '%s\n' "$hits" | head -n 20 >&2
  exit 1
fi
echo "check_standalone: no file refers outside the repository" >&2
