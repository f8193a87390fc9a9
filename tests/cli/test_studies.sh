#!/usr/bin/env bash
# Every study of cases/studies/ (the chapter's studies, docs/studies/) at every size: the study
# file is valid and `pulvis check` accepts every run it expands to (`pulvis sweep --dry-run`, one
# repeat), so that a change to a scene or to the scene format cannot silently break a study.
set -u
pulvis=$1
src=$2
tmp=$(mktemp -d)
fail=0
for study in "$src"/cases/studies/*.yaml; do
  sizes=$(sed -n '/^sizes:/,$p' "$study" | grep -E '^  [a-z_]+:' | sed 's/^  \([a-z_]*\):.*/\1/')
  for size in ${sizes:-""}; do
    if "$pulvis" sweep "$study" ${size:+--size "$size"} --set repeats=1 --dry-run --out "$tmp/d" \
        >"$tmp/log" 2>&1; then
      echo "ok: $(basename "$study") ${size}: $(tail -1 "$tmp/log" | cut -c1-110)"
    else
      echo "FAIL: $(basename "$study") ${size}"; grep -E "REFUSED|error" "$tmp/log" | head -5; fail=1
    fi
  done
done
rm -rf "$tmp"
exit $fail
