#!/usr/bin/env bash
# Commits the finished cases of a running `capsule sweep` folder (those with summary.json), so
# that a sweep longer than a session resumes from what is committed. The folder's .gitignore
# keeps cases/ out of `git status` (queued and running cases are no record); this script adds
# the small files of the finished ones by name, never result.h5, result.xmf or status.json.
# Usage: scripts/commit_sweep_cases.sh FOLDER [MESSAGE]
set -euo pipefail
dir=${1:?usage: scripts/commit_sweep_cases.sh FOLDER [MESSAGE]}
msg=${2:-"$dir: finished cases of the running sweep"}
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
files=("$dir/sweep.json")
[ -f "$dir/.gitignore" ] && files+=("$dir/.gitignore")
for s in "$dir"/cases/*/summary.json; do
  [ -e "$s" ] || continue
  for f in "$(dirname "$s")"/*; do
    case "$(basename "$f")" in
      result.h5 | result.xmf | status.json | *.lock | partial) ;;
      *) [ -f "$f" ] && files+=("$f") ;;
    esac
  done
done
git add -f -- "${files[@]}"
if git diff --cached --quiet; then echo "nothing new in $dir"; exit 0; fi
n=$(ls "$dir"/cases/*/summary.json 2>/dev/null | wc -l)
git commit -q -m "$msg ($n finished)" && git log --oneline -1
