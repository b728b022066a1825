# An installed copy reads only installed files: configure --prefix, make install,
# then, run from another folder with the build tree's data/ moved out of reach and
# every file open traced (strace), it finds its presets, cycles and courses in the
# prefix and opens nothing in the build tree. make uninstall then removes what it
# installed and nothing else.
set -u
command -v strace > /dev/null || apt-get install -y -qq strace > /dev/null
dir=$(mktemp -d)
git clone -q "$CI_ROOT" "$dir/src"
cd "$dir/src" || exit 1
export TESTTMP="$dir/t" HOME="$dir/t/home" EVBENCH_HISTFILE=/dev/null
unset EVBENCH_DATADIR XDG_DATA_HOME XDG_CONFIG_HOME
mkdir -p "$HOME"
. tests/bin/testlib.sh
install_checks() {
	p="$dir/prefix"
	if ! { autoreconf -fi && ./configure --prefix="$p" && make -j2 && make install; } > "$dir/build.log" 2>&1; then
		tail -30 "$dir/build.log" | sed 's/^/# /'
		false; ok "configure --prefix=\$dir/prefix && make install"
		return 1
	fi
	ok "configure --prefix=\$dir/prefix && make install"
	mv data data.away
	cd "$HOME" || exit 1
	ev="$p/bin/evbench"
	out=$("$ev" -nq -e 'vehicle list' 2>&1)
	contains "$out" "ttzero2011           $p/share/evbench/vehicles" "vehicle list: the installed presets"
	same "$("$ev" -nq -e 'vehicle use sedan-ev; show mass' 2>&1)" "mass 1613 kg" "an installed preset loads"
	"$ev" -nq -e 'run cycle udds; course use tt-mountain' > run.txt 2>&1; ok "an installed cycle and course load"
	if command -v strace > /dev/null; then
		strace -f -qq -e trace=open,openat,stat,newfstatat,access,readlink -o trace.txt \
		    "$ev" -nq -e 'vehicle list; vehicle use sedan-ev; run cycle udds; markov build; course use tt-mountain' \
		    > /dev/null 2>&1
		grep -q "$p/share/evbench/cycles/udds.csv" trace.txt; ok "the traced run reads the installed data"
		! grep -F "$dir/src" trace.txt | sed 's/^/# opened: /' | grep .
		ok "the traced run opens nothing in the build tree"
	else
		skip "file opens traced" "strace not installed"
	fi
	! grep -qF "$dir/src" "$ev"; ok "the installed program holds no build path"
	[ -f "$p/share/man/man1/evbench.1" ]; ok "the man page is installed"
	[ -f "$p/share/bash-completion/completions/evbench" ]; ok "the bash completion file is installed"
	cd "$dir/src" && mv data.away data
	echo mine > "$p/share/evbench/vehicles/mine.evb"
	make uninstall > "$dir/uninstall.log" 2>&1; ok "make uninstall"
	same "$(cd "$p" && find . -type f)" "./share/evbench/vehicles/mine.evb" \
	    "make uninstall removes what it installed and nothing else"
	done_testing
}
install_checks > "$dir/install.tap"
rc=$?
cat "$dir/install.tap"
awk '/^ok/ { p++ } /^not ok/ { f++ } END { printf "install: %d passed, %d failed\n", p, f }' \
    "$dir/install.tap" >> "$CI_SUMMARIES"
cd /
rm -rf "$dir"
exit $rc
