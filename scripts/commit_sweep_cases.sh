#!/usr/bin/env bash
# Commits the finished cases of a running `capsule sweep` folder (those with summary.json), so
# that a sweep longer than a session resumes from what is committed. Large and live files stay
# out (the folder's .gitignore: result.h5, status.json, partial/ ...).
# Usage: scripts/commit_sweep_cases.sh FOLDER [MESSAGE]
set -euo pipefail
dir=${1:?usage: scripts/commit_sweep_cases.sh FOLDER [MESSAGE]}
msg=${2:-"$dir: finished cases of the running sweep"}
cd "$(git -C "$(dirname "$0")" rev-parse --show-toplevel)"
files=("$dir/sweep.json")
[ -f "$dir/.gitignore" ] && files+=("$dir/.gitignore")
for s in "$dir"/cases/*/summary.json; do
  [ -e "$s" ] && files+=("$(dirname "$s")")
done
git add -- "${files[@]}"
if git diff --cached --quiet; then echo "nothing new in $dir"; exit 0; fi
n=$(ls "$dir"/cases/*/summary.json 2>/dev/null | wc -l)
git commit -q -m "$msg ($n finished)" && git log --oneline -1
