#!/usr/bin/env bash
# The committed corpus of malformed files (tests/fuzz/corpus/malformed, made by gapfill-make-malformed): each file
# gives `gapfill info` its pinned exit status and its clear, specific message (EXPECTED.tsv), and the generator
# still makes exactly the committed files. Args: $1 gapfill binary (the generator sits beside it).
set -u
bin=$1
here=$(cd "$(dirname "$0")/../fuzz/corpus/malformed" && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail=0
"$(dirname "$bin")/gapfill-make-malformed" "$tmp/gen" >/dev/null || { echo "FAIL: the generator failed"; exit 1; }
for f in "$tmp"/gen/*; do
  cmp -s "$f" "$here/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs from what gapfill-make-malformed makes now (regenerate the corpus)"; fail=1; }
done
checked=0
while IFS=$'\t' read -r name status message; do
  case "$name" in '#'*|'') continue ;; esac
  "$bin" info "$here/$name" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  [ "$rc" = "$status" ] || { echo "FAIL: $name: exit $rc, expected $status ($(cat "$tmp/err"))"; fail=1; continue; }
  if [ "$status" = 0 ]; then
    grep -qF -- "$message" "$tmp/out" || { echo "FAIL: $name: report lacks '$message'"; fail=1; }
  else
    [ "$(head -1 "$tmp/err")" = "gapfill: $here/$name: $message" ] || { echo "FAIL: $name: got '$(head -1 "$tmp/err")'"; fail=1; }
  fi
  checked=$((checked + 1))
done <"$here/EXPECTED.tsv"
[ "$checked" -ge 29 ] || { echo "FAIL: only $checked files checked"; fail=1; }
[ $fail = 0 ] && echo "malformed corpus: $checked files, each with its message"
exit $fail
