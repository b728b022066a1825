# Issue 12: shards cannot be silently mixed up. A shard names every setting that
# changes the numbers (gravity was missing) and dte merge names what differs; each
# shard carries a digest of its header and records, so an edited record (one
# edited field used to segfault dte merge), a changed header, a removed digest, a
# record out of range or an absurd count is refused with file and line.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-sh && cd sec-sh || exit 1
pre="vehicle use sedan-ev"
evb -e "$pre; dte train 4 seed=2; dte save m.dte" > /dev/null 2>&1
for i in 0 1; do
	evb -e "$pre; dte load m.dte; dte study 6 seed=1 shard=$i/2 out=s$i.dte" > /dev/null 2>&1
done
out=$(evb -e 'dte merge s0.dte s1.dte' 2>&1); rc=$?
same "$rc" 0 "two honest shards merge"
grep -q '^param gravity 9.81 m/s^2$' s0.dte; ok "the shard names gravity"
grep -q '^param dte.noise_temp ' s0.dte && grep -q '^param aux.per_degc ' s0.dte; ok "and the dte and aux settings"
same "$(tail -1 s0.dte | cut -c1-7)" "digest " "the shard ends with its digest"

merge() { evb -e "dte merge $*" 2>&1; }
# line PATTERN FILE: the number of the first line matching (the header grows with
# every new setting, so the tests do not hard-code line numbers).
line() { grep -n "$1" "$2" | head -1 | cut -d: -f1; }
# Settings that differ are refused by name, with both values.
evb -e "$pre; set gravity 9.7; dte load m.dte; dte study 6 seed=1 shard=1/2 out=g1.dte" > /dev/null 2>&1
same "$(merge s0.dte g1.dte)" "-e:1: dte merge: g1.dte does not belong with s0.dte: it was made with different settings: gravity (9.7 m/s^2 vs 9.81 m/s^2)" "a shard made with another gravity is refused by name"
evb -e "$pre; set mass 1700; set dte.noise_idle 2; dte load m.dte; dte study 6 seed=1 shard=1/2 out=g2.dte" > /dev/null 2>&1
contains "$(merge s0.dte g2.dte)" "different settings: mass (1700 kg vs 1613 kg), dte.noise_idle (2 % vs" "two settings that differ are both named"

# Edited records: the old segfault (a key-on error of 1e308), a finite edit, NaN.
status_of() { evb -e "dte merge $*" > /dev/null 2>&1; echo $?; }
awk '/^r 2 /{$8="1e308"} {print}' s0.dte > e1.dte
same "$(merge e1.dte s1.dte)" "-e:1: dte merge: e1.dte:$(line "^r 2 " s0.dte): a value is not finite or outside +-1e7 (edited?)" "an edited key-on error of 1e308 is refused with file and line"
same "$(status_of e1.dte s1.dte)" "1" "exit 1, not a crash"
for v in nan inf -inf 0x1p+1000; do
	awk -v v=$v '/^r 1 /{$9=v} {print}' s0.dte > e2.dte
	same "$(status_of e2.dte s1.dte)" "1" "a record field of $v: refused, no crash"
done
awk '/^r 1 /{$3="0x1.63d59844a6853p+3"} {print}' s0.dte > e3.dte
cmp -s s0.dte e3.dte && echo "# warning: edit did not apply"
contains "$(merge e3.dte s1.dte)" "e3.dte:$(line "^digest" s0.dte): the digest does not match the records and header: the file was edited or damaged; refused" "a plausible edited value is caught by the digest"
awk '/^r 0 /{$3="0x1.8p+7"} {print}' s0.dte > e4.dte
contains "$(merge e4.dte s1.dte)" "e4.dte:$(line "^r 0 " s0.dte): the ambient temperature is outside the shard's temps" "a record out of range is refused with its line"
# The in80 flag: the sixth number from the end of a record (in80 in95 in80_dist
# in95_dist yhat0 infeasible), whatever the number of estimators.
awk '/^r 0 /{$(NF-5)="2"} {print}' s0.dte > e5.dte
contains "$(merge e5.dte s1.dte)" "e5.dte:$(line "^r 0 " s0.dte): expected 0/1 interval flags" "a flag of 2 is refused"

# Headers: changed in both shards alike (still consistent), digest removed, old format.
sed 's/^seed 1$/seed 2/' s0.dte > h0.dte; sed 's/^seed 1$/seed 2/' s1.dte > h1.dte
contains "$(merge h0.dte h1.dte)" "h0.dte:$(line "^digest" s0.dte): the digest does not match" "a changed header is caught by the digest"
sed 's/^param gravity .*/param gravity 9.7 m\/s^2/' s0.dte > h2.dte
contains "$(merge h2.dte s1.dte)" "different settings: gravity (9.81 m/s^2 vs 9.7 m/s^2)" "an edited setting line is named"
grep -v '^digest' s0.dte > h3.dte
contains "$(merge h3.dte s1.dte)" "h3.dte:$(line "^end" s0.dte): expected \"digest HEX\" after the end line" "a removed digest is refused"
sed '1s/shard 3/shard 1/' s0.dte > h4.dte
contains "$(merge h4.dte s1.dte)" "older evbench, without a digest of its records" "a shard of the old format (no digest) is refused, with why"
sed 's/^n 6$/n 99999999999999999999999/' s0.dte > h5.dte
contains "$(merge h5.dte s1.dte)" "h5.dte:4: malformed or unexpected header line" "a count over 2^64 is refused before any arithmetic"
sed 's/^n 6$/n 1e300/' s0.dte > h6.dte
same "$(status_of h6.dte s1.dte)" "1" "a count of 1e300 is refused"
mkdir shard-dir
contains "$(merge shard-dir s1.dte)" "shard-dir: is a directory, not a file" "a directory is not a shard"
done_testing
