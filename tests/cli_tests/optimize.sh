# `mbtrack bench optimize`: runs, reports median_best, rejects bad options (sourced by cli_test.sh).

# optimize_expect_output NAME PATTERN CMD...: CMD must exit 0 and print a line matching PATTERN.
# (Patterns of expect_fail start with "error:" because grep would read a leading "--" as an option.)
optimize_expect_output() {
  local name="$1" pattern="$2"; shift 2
  local out
  if ! out="$("$@" 2>&1)"; then
    echo "FAIL $name: $out"; fail=1
  elif ! grep -qE "$pattern" <<<"$out"; then
    echo "FAIL $name: wanted /$pattern/, got: $out"; fail=1
  else
    echo "ok   $name"
  fi
}

optimize_expect_output optimize_pso "^median_best: [0-9.e+-]+$" \
  "$MBTRACK" bench optimize --algorithm pso --function rastrigin --dim 10 --seeds 3
optimize_expect_output optimize_de "^median_best: [0-9.e+-]+$" \
  "$MBTRACK" bench optimize --algorithm de --function rosenbrock --dim 4 --population 20 \
  --generations 50 --seeds 2 --threads 1
optimize_expect_output optimize_de_parallel "^evaluations: 400 per run$" \
  "$MBTRACK" bench optimize --algorithm de --variant parallel --function ackley --dim 3 \
  --population 8 --generations 50 --seeds 2
optimize_expect_output optimize_sphere_converges "^median_best: [0-9.]+e-[0-9]+$" \
  "$MBTRACK" bench optimize --algorithm pso --function sphere --dim 5 --particles 20 \
  --generations 200 --seeds 3
expect_fail optimize_unknown_function "error: --function: unknown test function 'griewank'" \
  "$MBTRACK" bench optimize --function griewank
expect_fail optimize_unknown_algorithm "error: --algorithm: unknown algorithm 'cmaes'" \
  "$MBTRACK" bench optimize --algorithm cmaes
expect_fail optimize_bad_population "error: --population must be at least 4" \
  "$MBTRACK" bench optimize --algorithm de --population 3
expect_fail optimize_bad_dim "error: --dim must be at least 2 for rosenbrock" \
  "$MBTRACK" bench optimize --function rosenbrock --dim 1
expect_fail optimize_bad_seeds "error: --seeds must be at least 1" \
  "$MBTRACK" bench optimize --seeds 0
expect_fail optimize_bad_dither "error: --dither must be finite and >= 0" \
  "$MBTRACK" bench optimize --algorithm de --dither -1
expect_fail optimize_bad_bounds "error: --bounds: unknown bound policy 'wrap'" \
  "$MBTRACK" bench optimize --algorithm de --bounds wrap
expect_fail optimize_particles_and_population "excludes" \
  "$MBTRACK" bench optimize --particles 8 --population 8
