# Files are written safely. Rewrites keep permission bits; a full disk
# (a 64 KiB tmpfs when mount works here, else ulimit -f) leaves the old file and
# fails with the reason, for results, shards and plots; SIGTERM, SIGHUP and SIGXFSZ
# in the middle of a dte study out=F leave F absent and no F.tmp.*; results that
# cannot be written to stdout (/dev/full, a closed pipe) stop with a message.
# A symbolic link is written through to its file. (Planted symlinks at the
# temporary name: tests/unit/t-security.)
. "$srcdir/tests/bin/testlib.sh"
cd "$TESTTMP" || exit 1
mkdir -p sec-aw && cd sec-aw || exit 1
unset DISPLAY WAYLAND_DISPLAY
tmps() { ls -a "$@" 2>/dev/null | grep -c '\.tmp\.'; }

# Permission bits survive a rewrite; a new file gets 0666 less the umask.
printf 't (s),v (km/h)\n0,0\n1,10\n2,20\n' > in.csv
evb -e 'import in.csv; export r.csv' 2> /dev/null
same "$(stat -c %a r.csv)" "644" "a new file: 0666 less umask 022"
chmod 600 r.csv; evb -e 'import in.csv; export r.csv' 2> /dev/null
same "$(stat -c %a r.csv)" "600" "rewriting a 0600 file keeps 0600"
chmod 640 r.csv; evb -e 'vehicle save r.csv' 2> /dev/null
same "$(stat -c %a r.csv)" "640" "vehicle save keeps 0640"
same "$(tmps .)" "0" "no temporaries left"

# A symbolic link is written through to its file (the temporary beside that file),
# and stays a link; a link to nothing is refused and left as it was.
mkdir -p kept && printf 'old\n' > kept/v.evb && chmod 640 kept/v.evb
ln -s kept/v.evb link.evb && ln -s kept dirlink && ln -s dirlink/v.evb link2.evb
evb -e 'set mass 400; vehicle save link.evb' 2> /dev/null
[ -L link.evb ] && [ "$(readlink link.evb)" = kept/v.evb ]; ok "vehicle save to a link: the link stays a link"
grep -q '^set mass 400 kg$' kept/v.evb; ok "vehicle save to a link: written to the file it names"
same "$(stat -c %a kept/v.evb)" "640" "the target keeps its permission bits"
evb -e 'set mass 500; export link2.evb' 2> /dev/null; evb -e 'set mass 500; vehicle save link2.evb' 2> /dev/null
[ -L link2.evb ] && grep -q '^set mass 500 kg$' kept/v.evb; ok "a link through a linked folder: written through"
same "$(tmps . kept)" "0" "no temporaries left beside the link or the target"
ln -s nowhere/x.evb dangling.evb
same "$(evb -e 'vehicle save dangling.evb' 2>&1)" \
    "-e:1: vehicle: dangling.evb: not written: a symbolic link to a missing file or folder (No such file or directory)" \
    "a link to nothing: refused with the reason"
[ -L dangling.evb ] && [ ! -e nowhere ]; ok "a link to nothing is left as it was"

# A full disk: the old file stays, the command fails with the reason.
full=""
if [ "$(id -u)" = 0 ] && mkdir -p disk && mount -t tmpfs -o size=64k tmpfs disk 2> /dev/null; then
	full=disk
	trap 'umount "$TESTTMP/sec-aw/disk" 2> /dev/null' EXIT
	echo "# full disk: a 64 KiB tmpfs"
	out=$(evb -e 'import in.csv; export disk/small.csv' 2>&1)
	same "$?" "0" "a small export fits"
	cp disk/small.csv small.orig
	head -c 60000 /dev/zero > disk/filler
	out=$(evb -e 'run constspeed 100 km/h; export disk/small.csv' 2>&1); rc=$?
	same "$rc" "1" "export to a full disk fails"
	contains "$out" "disk/small.csv: No space left on device" "and says why"
	cmp -s disk/small.csv small.orig; ok "the old file is intact"
	same "$(tmps disk)" "0" "no temporary left on the full disk"
	rm -f disk/filler
fi
echo "# file size limit: ulimit -f 16 (16 KiB)"
evb -e 'run constspeed 100 km/h; export big.csv' 2> /dev/null; cp big.csv big.orig
[ "$(wc -c < big.csv)" -gt 16384 ]; ok "the export is larger than the limit"
out=$( (ulimit -f 16; evb -e 'set mass 400; run constspeed 100 km/h; export big.csv') 2>&1); rc=$?
same "$rc" "1" "export over the file size limit fails (SIGXFSZ does not kill)"
contains "$out" "big.csv: File too large" "and says why"
cmp -s big.csv big.orig; ok "the old file is intact"
same "$(tmps .)" "0" "no temporary left"

# Plots are announced only when complete; a short one is refused, the old kept.
if command -v gnuplot > /dev/null 2>&1; then
	printf 't (s),v (km/h)\n0,0\n1,10\n2,20\n' > in.csv
	evb -e 'import in.csv; set plot.size 2000x2000; plot v to p.png; plot v to p.svg; plot v to p.pdf' 2> /dev/null
	cp p.png p.png.orig
	for f in p.png p.pdf; do
		out=$( (ulimit -f 4; evb -e "import in.csv; set plot.size 2000x2000; plot v to $f") 2>&1); rc=$?
		same "$rc" "1" "$f over the size limit fails"
		contains "$out" "truncated" "$f: the short file is recognised"
		case "$out" in *"wrote $f"*) false ;; *) true ;; esac; ok "$f is not announced"
	done
	cmp -s p.png p.png.orig; ok "the old PNG is intact"
	same "$(tmps .)" "0" "no temporary folder left by a failed plot"
	if [ -n "$full" ]; then
		head -c 40000 /dev/zero > disk/filler
		out=$(evb -e 'import in.csv; set plot.size 3000x3000; plot v to disk/q.png' 2>&1); rc=$?
		same "$rc" "1" "a PNG plot on a full disk fails"
		[ ! -e disk/q.png ]; ok "and leaves no file"
		same "$(tmps disk)" "0" "and no temporary"
		rm -f disk/filler
	fi
else
	echo "# gnuplot not installed: plot cases skipped"
fi

# Signals in the middle of dte study out=F: F absent or complete, no F.tmp.*.
evb -e 'vehicle use sedan-ev; dte train 4 seed=2; dte save m.dte' > /dev/null 2>&1
for sig in TERM HUP; do
	"$EVBENCH" -n -q -e "vehicle use sedan-ev; dte load m.dte; dte study 200000 seed=1 shard=0/1 out=s$sig.dte" > sig.out 2>&1 &
	pid=$!
	i=0; while [ $i -lt 100 ] && [ "$(tmps .)" = 0 ]; do sleep 0.1; i=$((i + 1)); done
	[ "$(tmps .)" != 0 ]; ok "SIG$sig: the study is writing its temporary"
	kill -$sig $pid; wait $pid; rc=$?
	case $sig in TERM) want=143 ;; HUP) want=129 ;; esac
	same "$rc" "$want" "SIG$sig: exits with 128+signal"
	[ ! -e s$sig.dte ]; ok "SIG$sig: no shard file"
	same "$(tmps .)" "0" "SIG$sig: no temporary left"
done
out=$( (ulimit -f 8; evb -e "vehicle use sedan-ev; dte load m.dte; dte study 200 seed=1 shard=0/1 out=sX.dte") 2>&1); rc=$?
same "$rc" "1" "SIGXFSZ: a shard over the size limit fails"
contains "$out" "File too large" "and says why"
[ ! -e sX.dte ]; ok "SIGXFSZ: no shard file"
same "$(tmps .)" "0" "SIGXFSZ: no temporary left"

# Results to a full or closed stdout: stop, say so, exit non-zero.
out=$(evb -e 'sweep sprocket 3 5 0.01 run fullthrottle' 2>&1 > /dev/full); rc=$?
same "$rc" "1" "results to /dev/full: exit 1"
same "$out" "evbench: standard output: No space left on device; results lost" "and the reason"
evb -e 'sweep sprocket 3 5 0.01 run fullthrottle; sweep sprocket 3 5 0.01 run fullthrottle' 2> pipe.err | head -1 > /dev/null
same "$(cat pipe.err)" "evbench: standard output: Broken pipe; results lost" "results to a closed pipe: the reason"
( evb -e 'sweep sprocket 3 5 0.01 run fullthrottle; sweep sprocket 3 5 0.01 run fullthrottle' 2> /dev/null; echo $? > pipe.rc ) | head -1 > /dev/null
same "$(cat pipe.rc)" "1" "results to a closed pipe: exit 1"
done_testing
