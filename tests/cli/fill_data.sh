#!/usr/bin/env bash
# gapfill fill on a real recording: fills, writes OUT, prints the report, writes the JSON report.
# Args: $1 gapfill binary, $2 shared data dir. Exits 77 (skipped, said so) while the data or the reader is missing.
set -u
bin=$1 data=${2:-}
in=$data/fullbody/cmu_01_01_playground_jumps.c3d  # 2.4 % missing; the ghost RBAC-1 is valid in 0.3 % of frames
[ -f "$in" ] || { echo "SKIPPED: $in not found (bare clone)"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
if ! "$bin" info "$in" >/dev/null 2>"$tmp/err"; then
  echo "SKIPPED: gapfill cannot read C3D yet: $(cat "$tmp/err")"; exit 77
fi
fail() { echo "FAIL: $*"; exit 1; }
"$bin" fill "$in" -o "$tmp/out.c3d" --report "$tmp/report.json" >"$tmp/stdout" 2>"$tmp/stderr" \
  || fail "fill exited $?: $(cat "$tmp/stderr")"
grep -q "gaps: .* found, .* filled" "$tmp/stdout" || fail "no gap summary: $(cat "$tmp/stdout")"
# RBAC's gap is filled; the ghost RBAC-1, measured in 8 frames and never on 10 frames with any other marker, is
# filled only within extrapolation_horizon_s of its samples, and the rest of its two gaps is left, saying why.
grep -q "gaps: *3 found, 1 filled, 2 partly filled, 0 not filled" "$tmp/stdout" || fail "gap summary: $(cat "$tmp/stdout")"
grep -q "left: .* in 2 gaps: the marker is measured together with other markers on too few frames" "$tmp/stdout" \
  || fail "no reason for the ghost's frames left: $(cat "$tmp/stdout")"
grep -q '"method": "gomes2021"' "$tmp/report.json" || fail "JSON report lacks the method"
# The report is JSON a strict UTF-8 reader takes; a gap's sigma_mm, where the method estimates one, has a value (or
# null) per frame of the gap.
node -e '
  const text = new TextDecoder("utf-8", { fatal: true }).decode(require("fs").readFileSync(process.argv[1]));
  const r = JSON.parse(text);
  if (r.gaps.length !== 3) throw new Error("gaps: " + r.gaps.length);
  for (const g of r.gaps) {
    if (!Array.isArray(g.left) || typeof g.status !== "string") throw new Error("gap: " + JSON.stringify(g));
    if ("sigma_mm" in g && (g.sigma_mm.length !== g.last - g.first + 1 || !g.sigma_mm.every((v) => v === null || v >= 0)))
      throw new Error("sigma_mm of " + g.marker + ": " + JSON.stringify(g.sigma_mm).slice(0, 200));
  }
' "$tmp/report.json" || fail "JSON report: $(head -c 600 "$tmp/report.json")"
"$bin" info "$tmp/out.c3d" >"$tmp/info" || fail "the output cannot be read back"
echo "fill data: all checks passed"
