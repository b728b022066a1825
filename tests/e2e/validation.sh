# docs/validation.md is generated (make validation): regenerating it from the code
# must give the committed file, so a physics change that moves a thesis number is
# seen in review. The scenario results themselves are pinned in
# tests/scripts/thesis-scenarios.evb.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1

# The full report takes ~5 s of CPU (20 trainings, two 1000-discharge studies): under
# valgrind that is many minutes, and its code paths are covered by the other tests.
if [ -n "${VALGRIND:-}" ]; then
	echo "# report regeneration skipped under valgrind"
else
	"$srcdir/scripts/validation" "$EVBENCH" "$TESTTMP/validation.md" 2> gen.err
	ok "scripts/validation regenerates the report"
	cmp -s "$TESTTMP/validation.md" "$srcdir/docs/validation.md"
	ok "docs/validation.md is up to date (else run make validation and review the diff)"
	if ! cmp -s "$TESTTMP/validation.md" "$srcdir/docs/validation.md"; then
		cat gen.err | sed 's/^/# /'
		diff "$srcdir/docs/validation.md" "$TESTTMP/validation.md" | head -20 | sed 's/^/# /'
	fi
	# The README's headline table is the report's.
	sed -n '/^<!-- headline -->$/,/^<!-- \/headline -->$/p' "$TESTTMP/validation.md" | sed '1d;$d' > head.txt
	missing=0
	while IFS= read -r l; do grep -qxF -e "$l" "$srcdir/README.md" || missing=1; done < head.txt
	[ -s head.txt ] && [ $missing -eq 0 ]
	ok "README.md shows the report's headline table (copy it from docs/validation.md)"
fi
# The generator refuses a gap over 5 % without a reason, and a missing result.
mkdir -p t/scripts t/docs
cp "$srcdir/scripts/validation" t/scripts/
printf 'echo == b\n' > t/scripts/thesis.evb
printf '@ROW|unexplained gap|1|2|s|\n' > t/scripts/validation.md.in
! sh t/scripts/validation "$EVBENCH" t/docs/v.md 2> err.txt
ok "a gap over 5 % without a reason stops the generation"
contains "$(cat err.txt)" "differs by +100.0 % from the thesis with no reason given" "and says which row"
printf '@ROW|missing|1|b.nothing|s|\n' > t/scripts/validation.md.in
! sh t/scripts/validation "$EVBENCH" t/docs/v.md 2> err.txt
ok "a missing result stops the generation"
contains "$(cat err.txt)" "no result b.nothing" "and names it"
[ ! -e t/docs/v.md ]
ok "nothing is written when the generation fails"
done_testing
