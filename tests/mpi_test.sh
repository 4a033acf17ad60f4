#!/usr/bin/env bash
# MPI rendering against one process: `mpirun -np N conetrace render` must write the same EXR bytes for every
# shadow and reflection mode and spp > 1, sum the work of all ranks in --stats-json, exit 2 with one message for
# a bad scene, and end the job without an image when a rank throws (exit 1) or dies. Usage: mpi_test.sh CONETRACE SCENES_DIR NP
set -euo pipefail
bin=$1 scenes=$2 np=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "mpi_test (-np $np): $*" >&2; exit 1; }
# Single-copy shared memory (CMA) is refused in many containers; plain copies work everywhere.
mpi=(mpirun --allow-run-as-root --oversubscribe --mca btl_vader_single_copy_mechanism none -np "$np")

stat() { sed -n "s/^  \"$2\": \\([^,]*\\),*$/\\1/p" "$1"; }

run_case() {
  local name=$1 scene=$2
  shift 2
  "$bin" render "$scene" -o "one-$name.exr" --stats-json "one-$name.json" --quiet "$@"
  "${mpi[@]}" "$bin" render "$scene" -o "mpi-$name.exr" --stats-json "mpi-$name.json" --quiet --threads "${threads:-1}" "$@" \
    || fail "$name: mpirun failed"
  cmp -s "one-$name.exr" "mpi-$name.exr" || fail "$name: the MPI image differs from the single-process one"
  [[ $(stat "mpi-$name.json" ranks) == "$np" ]] || fail "$name: stats do not record ranks = $np"
  [[ $(stat "mpi-$name.json" threads) == $((np * ${threads:-1})) ]] || fail "$name: threads is not the sum over ranks"
  local tiles
  tiles=$(tr -d ' \n' <"mpi-$name.json" | sed -n 's/.*"rank_tiles":\[\([0-9,]*\)\].*/\1/p')
  [[ $(tr ',' '\n' <<<"$tiles" | wc -l) -eq $np ]] || fail "$name: rank_tiles has not $np entries: '$tiles'"
  [[ $(($(tr ',' '+' <<<"$tiles"))) -eq $(( (72 + 15) / 16 * ((40 + 15) / 16) )) ]] || fail "$name: rank_tiles '$tiles' do not add up"
  for key in primary_rays shadow_rays reflection_rays cones cone_primitives; do
    [[ $(stat "mpi-$name.json" $key) == $(stat "one-$name.json" $key) ]] || fail "$name: $key is not summed over ranks"
  done
}

small=(--width 72 --height 40)
run_case cone-cone "$scenes/three-spheres.json" "${small[@]}" --spp 1
run_case rays-spp3 "$scenes/three-spheres.json" "${small[@]}" --spp 3 --shadows rays --shadow-samples 4
run_case hard-mirror "$scenes/glossy.json" "${small[@]}" --spp 2 --shadows hard --reflections mirror
run_case rays-rays "$scenes/glossy.json" "${small[@]}" --spp 2 --shadows rays --reflections rays --glossy-samples 4 \
  --shadow-samples 4
run_case cone-cone-glossy "$scenes/glossy.json" "${small[@]}" --spp 2
run_case bunny-visibility "$scenes/bunny.json" "${small[@]}" --aov visibility
threads=2 run_case two-threads-per-rank "$scenes/glossy.json" "${small[@]}" --spp 2 --reflections rays --glossy-samples 4

# A bad scene: exit 2 from every rank, one message.
printf '{"camera": {"eye": [0,0,1], "look_at": [0,0,0], "fov": 40}, "image": {"width": 8, "height": 8},\n "objects": [{"type": "sphere", "center": [0,0,0], "radius": -1}]}\n' >bad.json
set +e
"${mpi[@]}" "$bin" render bad.json -o bad.png 2>bad.err
code=$?
set -e
[[ $code -eq 2 ]] || { cat bad.err >&2; fail "bad scene: mpirun exited $code, expected 2"; }
[[ $(grep -c "objects\[0\].radius" bad.err) -eq 1 ]] || { cat bad.err >&2; fail "bad scene: not exactly one message"; }
[[ ! -e bad.png ]] || fail "bad scene: an image was written"

# An exception on any rank (injected: CONETRACE_MPI_FAIL_RANK=R throws on rank R after its first tile) ends the
# whole job with exit 1, a message naming the rank, and neither image nor statistics. The frame is large enough
# (900 tiles) that every rank gets tiles before the others could finish it; the job ends at the first tile.
ranks=(1 0)
((np > 2)) && ranks+=($((np - 1)))
for rank in "${ranks[@]}"; do
  set +e
  CONETRACE_MPI_FAIL_RANK=$rank "${mpi[@]}" -x CONETRACE_MPI_FAIL_RANK "$bin" render "$scenes/glossy.json" \
    --width 640 --height 360 --spp 4 --threads 1 -o failed.png --stats-json failed.json 2>failed.err
  code=$?
  set -e
  [[ $code -eq 1 ]] || { cat failed.err >&2; fail "failure on rank $rank: mpirun exited $code, expected 1"; }
  grep -q "rank $rank on .* failed: injected failure" failed.err || { cat failed.err >&2; fail "failure on rank $rank: no message"; }
  [[ -z $(ls -A | grep 'failed' | grep -v '^failed.err$') ]] || fail "failure on rank $rank: an output was written"
done

# A rank that dies mid-render ends the whole job, and no image is written.
"${mpi[@]}" "$bin" render "$scenes/glossy.json" -o killed.png --width 1280 --height 720 --spp 64 --threads 1 \
  2>killed.err &
launcher=$!
victim=
for _ in $(seq 200); do
  for child in $(pgrep -P "$launcher" || true); do
    if tr '\0' '\n' <"/proc/$child/environ" 2>/dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$child; fi
  done
  [[ -n $victim ]] && break
  sleep 0.05
done
[[ -n $victim ]] || { kill "$launcher"; fail "rank 1 never started"; }
sleep 0.5
kill -9 "$victim"
set +e
wait "$launcher"
code=$?
set -e
[[ $code -ne 0 ]] || fail "the job survived a killed rank"
[[ -z $(ls -A | grep killed | grep -v '^killed.err$') ]] || fail "an image was written although a rank died"
grep -qi "rank 1\|signal 9\|killed" killed.err || { cat killed.err >&2; fail "no message names the dead rank"; }
echo "mpi_test (-np $np): ok"
