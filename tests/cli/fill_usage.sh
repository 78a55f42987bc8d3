#!/usr/bin/env bash
# gapfill fill: usage and option errors exit 2 with the validation message. Args: $1 gapfill binary, $2 data dir.
set -u
bin=$1
fail() { echo "FAIL: $*"; exit 1; }
expect() {  # expect STATUS MESSAGE ARGS...
  local want=$1 msg=$2; shift 2
  local err; err=$("$bin" "$@" 2>&1 >/dev/null); local rc=$?
  [ "$rc" -eq "$want" ] || fail "gapfill $* exited $rc, expected $want ($err)"
  grep -qF -- "$msg" <<<"$err" || fail "gapfill $*: expected '$msg' in: $err"
}
expect 2 "gapfill: fill takes an input FILE, or several files and folders with -o OUTDIR" fill
expect 2 "gapfill: missing --output" fill in.csv
expect 2 "gapfill: method = nope: no such method" fill in.csv -o out.csv --method nope
expect 2 "gapfill: max_auxiliary_markers = 0: must be at least 1" fill in.csv -o out.csv --set max_auxiliary_markers=0
expect 2 "gapfill: option ukf_alpha: 'x' is not a finite number" fill in.csv -o out.csv --set ukf_alpha=x
expect 2 "gapfill: unknown option 'bogus'" fill in.csv -o out.csv --set bogus=1
expect 2 "gapfill: --set takes name=value, not 'noequals'" fill in.csv -o out.csv --set noequals
expect 3 "gapfill: /nonexistent/in.csv: cannot open the file" fill /nonexistent/in.csv -o out.csv
expect 2 "gapfill: --force, --manifest and --shard are for a batch" fill in.csv -o out.csv --force
expect 2 "gapfill: --report is for one file; a batch writes a manifest (--manifest)" fill a.csv b.csv -o out/ --report r.json
expect 2 "gapfill: -j: -1 must be in [0, 1024] (0: one per core)" fill in.csv -o out.csv -j -1
expect 2 "gapfill: --shard: '3/3' is not K/N with 0 <= K < N" fill a.csv b.csv -o out/ --shard 3/3
expect 3 "gapfill: /nonexistent/dir: no such file or folder" fill /nonexistent/dir -o out/
touch "${TMPDIR:-/tmp}/gapfill-usage-$$.c3d"
expect 2 "gapfill: -o ${TMPDIR:-/tmp}/gapfill-usage-$$.c3d is a file; a batch writes into a folder" fill a.csv b.csv -o "${TMPDIR:-/tmp}/gapfill-usage-$$.c3d"
rm -f "${TMPDIR:-/tmp}/gapfill-usage-$$.c3d"
"$bin" --help | grep -qF "gapfill fill IN -o OUT" || fail "--help does not list fill"
"$bin" --version | grep -qE "^gapfill [0-9]+\.[0-9]+\.[0-9]+$" || fail "--version: $("$bin" --version 2>&1)"
for c in info convert fill knockout eval bench; do
  out=$("$bin" "$c" --help 2>&1) || fail "gapfill $c --help exited $?: $out"
  grep -qF "usage: gapfill $c " <<<"$out" || fail "gapfill $c --help: $out"
done
"$bin" fill --help | grep -qF "  max_auxiliary_markers=6" || fail "fill --help does not list the options"
echo "fill usage: all checks passed"
