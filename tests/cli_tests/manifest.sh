# Sourced by tests/cli_test.sh: whole datasets (issue 13 part 4). A manifest of two depth
# sequences, a multi-view folder and a missing folder: every sequence gets its folder, the
# missing one fails alone; shards 1/2 and 2/2 together write exactly the unsharded run's poses
# (timing field "ms" aside); --resume after a killed run finishes the rest and redoes nothing.
man="$tmp/manifest"
fast=(--particles 16 --generations 6 --init-orientations 4 --init-screen-generations 4 --init-refine 1
      --init-generations 6 --seed 3)
expect_ok man_synth_a "$MBTRACK" synth --out "$man/data/seq_a" --frames 4 --seed 21
expect_ok man_synth_b "$MBTRACK" synth --out "$man/data/seq_b" --frames 4 --seed 22
expect_ok man_synth_c "$MBTRACK" synth --out "$man/data/views_c" --frames 3 --seed 23 --object cuboid --views 2
printf '# three sequences and a missing one\ndata/seq_a\ndata/missing\n\ndata/seq_b\ndata/views_c\n' >"$man/list.txt"

strip_ms() { sed -E 's/"ms":[-+0-9.eE]+,?//' "$1"; }
# same_poses NAME DIR_A DIR_B: every sequence's poses equal but for the timing field.
same_poses() {
  local s ok=1
  for s in seq_a seq_b views_c; do
    cmp -s <(strip_ms "$2/$s/poses.jsonl") <(strip_ms "$3/$s/poses.jsonl") && [ -s "$2/$s/poses.jsonl" ] || ok=0
  done
  if [ $ok = 1 ]; then echo "ok   $1"; else echo "FAIL $1: $(ls -R "$2" "$3" | head -c 400)"; fail=1; fi
}

out="$("$MBTRACK" track --manifest "$man/list.txt" --out "$man/all" "${fast[@]}" 2>&1)"; rc=$?
if [ $rc = 1 ] && grep -q '^tracked: 3$' <<<"$out" && grep -q '^failed: 1$' <<<"$out" &&
   grep -qE '^missing +failed .*no such sequence folder \(manifest line 3\)' <<<"$out" &&
   grep -qE '^seq_b +tracked +4 ' <<<"$out" && [ -s "$man/all/views_c/poses.jsonl" ] &&
   grep -q '^settings: .*--seed 3' "$man/all/seq_a/report.txt" && grep -q '^frames: 4$' "$man/all/seq_a/report.txt"; then
  echo "ok   man_run_all"
else
  echo "FAIL man_run_all: rc=$rc $out"; fail=1
fi

expect_ok man_shard_1 "$MBTRACK" track --manifest "$man/list.txt" --out "$man/shards" --shard 1/2 "${fast[@]}"
expect_fail man_shard_2 "1 of 2 sequences failed" \
  "$MBTRACK" track --manifest "$man/list.txt" --out "$man/shards" --shard 2/2 "${fast[@]}"
same_poses man_shards_equal_unsharded "$man/all" "$man/shards"

# A killed run (as a scheduler's pre-emption does): kill -9 once the first sequence is finished.
"$MBTRACK" track --manifest "$man/list.txt" --out "$man/killed" "${fast[@]}" >/dev/null 2>&1 &
pid=$!
for _ in $(seq 600); do [ -e "$man/killed/seq_a/report.txt" ] && break; sleep 0.05; done
kill -9 $pid 2>/dev/null; wait $pid 2>/dev/null
cp "$man/killed/seq_a/poses.jsonl" "$man/seq_a_before_resume"
out="$("$MBTRACK" track --manifest "$man/list.txt" --out "$man/killed" --resume "${fast[@]}" 2>&1)"
if grep -qE '^\[1/4\] seq_a: skipped$' <<<"$out" && cmp -s "$man/seq_a_before_resume" "$man/killed/seq_a/poses.jsonl" &&
   ! ls -A "$man/killed"/*/ | grep -q '\.tmp-'; then
  echo "ok   man_resume_after_kill"
else
  echo "FAIL man_resume_after_kill: $out"; fail=1
fi
same_poses man_resumed_equal_unsharded "$man/all" "$man/killed"
out="$("$MBTRACK" track --manifest "$man/list.txt" --out "$man/killed" --resume "${fast[@]}" 2>&1)"
if grep -q '^skipped: 3$' <<<"$out" && grep -q '^tracked: 0$' <<<"$out"; then
  echo "ok   man_resume_redoes_nothing"
else
  echo "FAIL man_resume_redoes_nothing: $out"; fail=1
fi
expect_fail man_resume_other_settings "made with other settings" \
  "$MBTRACK" track --manifest "$man/list.txt" --out "$man/killed" --resume "${fast[@]}" --tile 48

expect_fail man_missing_manifest "nope.txt: cannot open the manifest" \
  "$MBTRACK" track --manifest "$man/nope.txt" --out "$man/x"
expect_fail man_input_and_manifest "needs --input .*or --manifest" \
  "$MBTRACK" track --manifest "$man/list.txt" --input "$man/data/seq_a" --out "$man/x"
expect_fail man_bad_shard "shard must be I/N" \
  "$MBTRACK" track --manifest "$man/list.txt" --out "$man/x" --shard 3/2
expect_fail man_resume_without_manifest "go with --manifest" \
  "$MBTRACK" track --input "$man/data/seq_a" --out "$man/x.jsonl" --resume

# The documented cluster examples (docs/datasets/) as a scheduler would run them: a Slurm array
# of two tasks (srun stubbed) and the Kubernetes Indexed Job's command for indices 0 and 1.
docs="$(dirname "$0")/../docs/datasets"
mkdir -p "$man/bin" "$man/logs"
printf '#!/bin/sh\nexec "$@"\n' >"$man/bin/srun"
ln -sf "$(cd "$(dirname "$MBTRACK")" && pwd)/$(basename "$MBTRACK")" "$man/bin/mbtrack"
chmod +x "$man/bin/srun"
for task in 1 2; do
  PATH="$man/bin:$PATH" MANIFEST="$man/list.txt" OUT="$man/slurm" SLURM_ARRAY_TASK_ID=$task SLURM_ARRAY_TASK_COUNT=2 \
    SLURM_CPUS_PER_TASK=1 bash "$docs/slurm_track.sbatch" >"$man/slurm_$task.txt" 2>&1
done
k8s_cmd="$(sed -n '/- >-/,/--seed 1/p' "$docs/track_indexed_job.yaml" | tail -n +2 | tr -s ' \n' ' ' |
  sed "s|/data/hands/list.txt|$man/list.txt|; s|/data/hands/runs|$man/k8s|; s|/8 |/2 |")"
for index in 0 1; do PATH="$man/bin:$PATH" JOB_COMPLETION_INDEX=$index sh -c "$k8s_cmd" >"$man/k8s_$index.txt" 2>&1; done
if [ "$(cat "$man"/slurm/*/report.txt | grep -c '^settings:')" = 3 ] &&
   [ "$(cat "$man"/k8s/*/report.txt | grep -c '^settings:')" = 3 ] && grep -q '^tracked: 2$' "$man/slurm_1.txt" &&
   grep -q '^tracked: 1$' "$man/k8s_1.txt"; then
  echo "ok   man_cluster_examples"
else
  echo "FAIL man_cluster_examples: $(tail -n 3 "$man"/slurm_*.txt "$man"/k8s_*.txt)"; fail=1
fi
