#!/usr/bin/env bash
# Byte-identity check for changes of structure: runs every canonical scenario at its default
# resolution (the impacts to 1 s: at Δd 0.15 m their tanks leave the domain), compare-variants resting-body and the bench's
# scenes at their check sizes, and hashes timeseries.csv, the last VTU snapshot and the bench
# scenes' state (not variants.csv: it holds wall times, and its drift columns come from the
# hashed time series). Compares with scripts/same-bytes.sha256, or writes it.
# usage: scripts/same-bytes.sh [--write] [BIN]   (BIN defaults to target/release/sphpms)
#        ONLY=REGEX scripts/same-bytes.sh [BIN]  prints the hashes of the matching jobs only
# Runs two jobs at a time on one thread each (results are the same on any thread count);
# about 15 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
write=0
if [[ "${1:-}" == "--write" ]]; then write=1; shift; fi
bin=$(realpath "${1:-target/release/sphpms}")
list=scripts/same-bytes.sha256
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
jobs=()
for f in scenarios/*.toml; do
  name=$(basename "$f" .toml)
  case $name in
    impact-*) jobs+=("scenario $name --set numerics.end_time=1.0") ;;
    *) jobs+=("scenario $name") ;;
  esac
done
jobs+=("compare-variants resting-body")
for scene in water soil soil-body water-box soil-box plane-water plane-water-box plane-soil-box; do
  for size in 3000 20000 200000; do jobs+=("bench-digest $scene $size 12"); done
done
if [[ -n "${ONLY:-}" ]]; then
  mapfile -t jobs < <(printf '%s\n' "${jobs[@]}" | grep -E -- "$ONLY")
fi
printf '%s\n' "${jobs[@]}" | awk '{print NR "\t" $0}' > "$work/jobs"
run() {
  local n=$1; shift
  local out="$work/$n" quiet=()
  [[ $1 == scenario ]] && quiet=(--quiet)
  mkdir -p "$out"
  if [[ $1 == bench-digest ]]; then
    "$bin" --threads 2 "$@" > "$out/digest" 2> "$out.log" || echo "exit $? : $*" >> "$out.log"
    return
  fi
  "$bin" --threads 1 "$@" --out "$out" "${quiet[@]}" > "$out.log" 2>&1 || echo "exit $? : $*" >> "$out.log"
}
export -f run; export bin work
sed 's/\t/ /' "$work/jobs" | xargs -P 2 -L 1 bash -c 'run "$@"' _
{
  while IFS=$'\t' read -r n cmd; do
    out="$work/$n"
    (cd "$out" && find . -name timeseries.csv | sort | while read -r f; do
      echo "$cmd :: $f $(sha256sum "$f" | cut -c1-16)"
    done
    for d in $(find . -name particles.pvd -printf '%h\n' | sort); do
      last=$(ls "$d"/particles_*.vtu | sort | tail -1)
      echo "$cmd :: $last $(sha256sum "$last" | cut -c1-16)"
    done)
    [[ -f "$out/digest" ]] && echo "bench-digest :: $(cat "$out/digest")"
    grep -h "^exit" "$out.log" | sed "s|^|$cmd :: |" || true
  done < "$work/jobs"
} > "$work/hashes"
if [[ -n "${ONLY:-}" ]]; then
  cat "$work/hashes"
elif [[ $write == 1 ]]; then
  cp "$work/hashes" "$list"
  echo "wrote $list ($(wc -l < "$list") lines)"
elif diff "$list" "$work/hashes"; then
  echo "same bytes: $(wc -l < "$list") hashes"
else
  echo "bytes differ from $list (lines above: < stored, > now)"; exit 1
fi
