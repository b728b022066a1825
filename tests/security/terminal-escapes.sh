# Issue 12: control characters from files never reach the terminal. A CSV header
# or file name holding ESC (a terminal escape sequence: clear screen, set title),
# BEL or a C1 control (U+009B, CSI) is shown escaped as \xHH, in listings,
# informational lines and error messages alike; printable UTF-8 stays as it is.
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-te && cd sec-te || exit 1
esc=$(printf '\033') bel=$(printf '\007') csi=$(printf '\302\233')
printf 't (s),v%s[2J%s]0;pwned%s (km/h),w%s31m,caf\303\251\n0,0,1,2\n1,10,2,3\n' "$esc" "$esc" "$bel" "$csi" > h.csv
out=$(evb -e 'import h.csv; runs' 2>&1)
case $out in *"$esc"*|*"$bel"*|*"$csi"*) false ;; *) true ;; esac; ok "no ESC, BEL or CSI byte reaches the terminal"
contains "$out" 'v\x1b[2J\x1b]0;pwned\x07' "ESC and BEL in a header shown as \\xHH"
contains "$out" 'w\xc2\x9b31m' "a UTF-8 C1 control shown as \\xHH"
contains "$out" "café" "printable UTF-8 kept"
cp h.csv "n${esc}]0;x${bel}.csv"
out=$("$EVBENCH" -n -e "import \"n${esc}]0;x${bel}.csv\"" 2>&1)
case $out in *"$esc"*|*"$bel"*) false ;; *) true ;; esac; ok "a file name with ESC: informational line escaped"
contains "$out" 'n\x1b]0;x\x07' "and shown as \\xHH"
out=$(evb -e "import h.csv; plot nosuch${esc}[31m" 2>&1)
case $out in *"$esc"*) false ;; *) true ;; esac; ok "an error message naming it is escaped too"
contains "$out" 'nosuch\x1b[31m' "as \\xHH"
out=$(evb -e "source missing${esc}[2J.evb" 2>&1)
same "$out" '-e:1: source: missing\x1b[2J.evb: No such file or directory' "a missing file's name escaped in the error"
done_testing
