# Sourced by tests/cli_test.sh: mbtrack plot of a tab-separated table.
printf 'views\tmethod\tobject\terror_mm\n1\thope\tbox\t9.5\n2\thope\tbox\t6\n1\thand-only\tbox\t12\n2\thand-only\tbox\t-\n1\thope\tball\t7\n' >"$tmp/table.tsv"
out="$("$MBTRACK" plot --tsv "$tmp/table.tsv" --out "$tmp/table.png" --x views --y error_mm --series method --panels object 2>&1)"
if grep -q "2 panels, 4 points" <<<"$out" && [ -s "$tmp/table.png" ]; then
  echo "ok   plot_table"; else echo "FAIL plot_table: $out"; fail=1; fi
expect_fail plot_column "no column \"speed\"" "$MBTRACK" plot --tsv "$tmp/table.tsv" --out "$tmp/t.png" --x views --y speed
expect_fail plot_filter "no rows" "$MBTRACK" plot --tsv "$tmp/table.tsv" --out "$tmp/t.png" --x views --y error_mm --where object=cup
printf 'views\terror_mm\n1\tabc\n' >"$tmp/bad.tsv"
expect_fail plot_number "bad.tsv:2.*not a number" "$MBTRACK" plot --tsv "$tmp/bad.tsv" --out "$tmp/t.png" --x views --y error_mm
