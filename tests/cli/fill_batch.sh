#!/usr/bin/env bash
# gapfill fill IN... -o OUTDIR: a folder with good, corrupt, unwritable-output and already-done files gives the
# outputs (byte for byte those of one-file fills), manifest rows and exit status it should; a batch killed mid-run
# and started again completes with no half-written file and fills no file again that its journal had finished.
# Args: $1 gapfill binary.
set -u
source "$(dirname "$0")/lib/walker.sh"
cd "$dir"
synth_to() { "$synth" --frames "$1" --seed "$2" --gaps -o "$3" || fail "gapfill-synth $3"; }
row() { grep -F "{\"file\": \"$2\"," "$1" || fail "no manifest row for $2 in $1: $(cat "$1")"; }
status_of() { row "$1" "$2" | sed -E 's/.*"status": "([^"]*)".*/\1/'; }

mkdir -p in/sub in/blocked out
synth_to 400 1 in/a.c3d
synth_to 400 2 in/sub/b.trc
synth_to 400 3 in/c.csv
synth_to 400 4 in/blocked/d.csv
printf 'not a trial\n' >in/bad.c3d
printf 'notes\n' >in/README.md        # not a trial file: a folder walk leaves it out
touch out/blocked                     # a file where the folder out/blocked must go: d.csv cannot be written

# The reference: each good file filled alone.
for f in a.c3d sub/b.trc c.csv blocked/d.csv; do
  mkdir -p "ref/$(dirname "$f")"
  "$gapfill" fill "in/$f" -o "ref/$f" >/dev/null || fail "one-file fill of $f"
done

# Already done: a.c3d filled by an earlier batch with the same options.
"$gapfill" fill in/a.c3d -o out/ >/dev/null || fail "batch of a.c3d alone exited $?"
cmp -s ref/a.c3d out/a.c3d || fail "a.c3d from a batch differs from the one-file fill"
before=$(stat -c %Y.%y out/a.c3d)

"$gapfill" fill in -o out -j 2 >stdout 2>stderr
rc=$?
[ "$rc" -eq 5 ] || fail "a batch with failures exited $rc, expected 5: $(cat stderr)"
m=out/gapfill-manifest.jsonl
[ "$(wc -l <"$m")" -eq 5 ] || fail "expected 5 manifest rows: $(cat "$m")"
[ "$(status_of "$m" a.c3d)" = skipped ] || fail "a.c3d: $(row "$m" a.c3d)"
[ "$(stat -c %Y.%y out/a.c3d)" = "$before" ] || fail "a.c3d was written again"
for f in sub/b.trc c.csv; do
  s=$(status_of "$m" "$f")
  [ "$s" = filled ] || [ "$s" = "partly filled" ] || fail "$f: $(row "$m" "$f")"
  cmp -s "ref/$f" "out/$f" || fail "$f from the batch differs from the one-file fill"
done
[ "$(status_of "$m" bad.c3d)" = failed ] || fail "bad.c3d: $(row "$m" bad.c3d)"
row "$m" bad.c3d | grep -qF '"message": "' || fail "bad.c3d has no message"
grep -qF "in/bad.c3d: " stderr || fail "the failure of bad.c3d is not on stderr: $(cat stderr)"
[ "$(status_of "$m" blocked/d.csv)" = failed ] || fail "blocked/d.csv: $(row "$m" blocked/d.csv)"
row "$m" blocked/d.csv | grep -qF "cannot make its folder" || fail "blocked/d.csv: $(row "$m" blocked/d.csv)"
grep -q README "$m" && fail "README.md was taken for a trial"
grep -qE '^5 files: 2 filled, 1 skipped, 2 failed in' stdout || fail "summary: $(cat stdout)"
[ -z "$(find out -name '*.gapfill-tmp-*')" ] || fail "temporary files left: $(find out -name '*.gapfill-tmp-*')"

# Unblocked and without the corrupt file, the batch completes: only d.csv is filled, the rest skipped; exit 0 when
# every file is completely filled.
rm out/blocked in/bad.c3d
"$gapfill" fill in -o out >stdout 2>stderr
rc=$?
cmp -s ref/blocked/d.csv out/blocked/d.csv || fail "blocked/d.csv after unblocking differs"
for f in a.c3d sub/b.trc c.csv; do [ "$(status_of "$m" "$f")" = skipped ] || fail "second run: $(row "$m" "$f")"; done
left=$(grep -c '"samples_left": [1-9]' "$m")
if [ "$left" -eq 0 ]; then [ "$rc" -eq 0 ] || fail "everything filled, exit $rc"; else [ "$rc" -eq 5 ] || fail "samples left, exit $rc"; fi
# --force fills again; other options are not "the same fill".
"$gapfill" fill in -o out --force >/dev/null
grep -q '"status": "skipped"' "$m" && fail "--force skipped a file: $(cat "$m")"
"$gapfill" fill in -o out --set fusion_steepness=5 >/dev/null
grep -q '"status": "skipped"' "$m" && fail "other options skipped a file: $(cat "$m")"

# A progress line on a terminal only (script(1) gives the batch one); none in a pipe, as above.
[ -s stderr ] && fail "a batch in a pipe printed: $(cat stderr)"
if command -v script >/dev/null; then
  script -qec "$gapfill fill in -o tty-out -j 1" /dev/null >tty.log 2>&1
  grep -qE '\[#+ *\] 4/4 files, [0-9.]+ files/min, 0:00 left' tty.log || fail "no progress line on a terminal: $(cat -v tty.log)"
fi

# An input that is its own output is refused, and left as it was.
cp ref/c.csv same.csv
"$gapfill" fill same.csv ref/c.csv -o . >stdout 2>stderr
[ $? -eq 5 ] || fail "a batch whose output is its input exited $?"
grep -qF "same.csv: the output would replace its input; choose another -o" stderr || fail "same.csv: $(cat stderr)"
cmp -s same.csv ref/c.csv || fail "same.csv was changed"

# Killed mid-run (SIGKILL: nothing can tidy up), then started again.
mkdir -p big
for s in 1 2 3 4 5 6; do synth_to 2400 "$s" "big/t$s.c3d"; done
"$gapfill" fill big -o ref-big -j 1 >/dev/null
"$gapfill" fill big -o run -j 1 >/dev/null 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  [ "$(cat run/gapfill-manifest.jsonl 2>/dev/null | wc -l)" -ge 2 ] && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
done_before=$(ls run/*.c3d 2>/dev/null | wc -l)
[ "$done_before" -ge 2 ] && [ "$done_before" -lt 6 ] ||
  fail "the kill came at $done_before of 6 files: the test needs it mid-run"
for f in run/*.c3d; do cmp -s "$f" "ref-big/$(basename "$f")" || fail "$f is a half-written or wrong file"; done
# The files the journal says were finished must not be filled again. An output renamed into place just before the
# kill, whose row the kill prevented, has no record of the options it was made with, so it is filled again (the
# same bytes, checked below).
declare -A stamp
for f in run/*.c3d; do
  grep -F "{\"file\": \"$(basename "$f")\"," run/gapfill-manifest.jsonl | grep -qvF '"status": "failed"' &&
    stamp[$f]=$(stat -c %y "$f")
done
[ "${#stamp[@]}" -ge 2 ] || fail "the journal held ${#stamp[@]} finished rows at the kill: $(cat run/gapfill-manifest.jsonl)"
"$gapfill" fill big -o run -j 1 >/dev/null || fail "the resumed batch exited $?"
for s in 1 2 3 4 5 6; do cmp -s "run/t$s.c3d" "ref-big/t$s.c3d" || fail "t$s.c3d after resuming differs"; done
for f in "${!stamp[@]}"; do [ "$(stat -c %y "$f")" = "${stamp[$f]}" ] || fail "$f was filled twice"; done
[ "$(grep -c '"status": "skipped"' run/gapfill-manifest.jsonl)" -eq "${#stamp[@]}" ] || fail "skipped rows: $(cat run/gapfill-manifest.jsonl)"
[ "$(wc -l <run/gapfill-manifest.jsonl)" -eq 6 ] || fail "manifest after resuming: $(cat run/gapfill-manifest.jsonl)"
[ -z "$(find run -name '*.gapfill-tmp-*')" ] || fail "temporary files left after resuming"
echo "fill batch: all checks passed ($done_before of 6 done when killed)"
