# Sourced by the CLI tests that fill one folder two ways. same_batch ONE OTHER FILES WHAT: OTHER holds exactly the
# outputs of the batch in ONE (FILES of them), byte for byte, and a manifest with the same rows but for the
# seconds; WHAT names OTHER's way in messages. Needs fail() (lib/walker.sh).
same_batch() {
  local one=$1 other=$2 files=$3 what=$4 f
  (cd "$one" && find . -type f ! -name gapfill-manifest.jsonl ! -path './manifests/*' | sort) >"$one.list"
  (cd "$other" && find . -type f ! -name gapfill-manifest.jsonl ! -path './manifests/*' | sort) >"$other.list"
  [ "$(wc -l <"$one.list")" -eq "$files" ] || fail "the single-machine batch wrote $(wc -l <"$one.list") files"
  diff "$one.list" "$other.list" >/dev/null || fail "$what wrote other files: $(diff "$one.list" "$other.list")"
  while read -r f; do cmp -s "$one/$f" "$other/$f" || fail "$f differs between $what and one batch"; done <"$one.list"
  strip() { sed -E 's/"seconds": [0-9.]+/"seconds": _/' "$1" | LC_ALL=C sort; }
  [ "$(strip "$one/gapfill-manifest.jsonl")" = "$(strip "$other/gapfill-manifest.jsonl")" ] ||
    fail "the manifest of $what differs from one batch's"
}
