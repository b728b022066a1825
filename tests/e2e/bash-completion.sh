# The bash completion file (completion/evbench): options, and the command text after
# -e completing as at the prompt (from evbench --complete), user presets included.
. "$srcdir/tests/bin/testlib.sh"
command -v bash > /dev/null || { echo "# bash not installed"; exit 77; }
cd "$TESTTMP" || exit 1
# comp WORD...: what the completion offers for the last WORD, one a line
comp() {
	bash -c '. "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _evbench
		printf "%s\n" "${COMPREPLY[@]}"' _ "$srcdir/completion/evbench" "$EVBENCH" "$@"
}
same "$(bash -c '. "$1"; complete -p evbench' _ "$srcdir/completion/evbench")" \
    "complete -F _evbench evbench" "registers _evbench for evbench"
same "$(comp --no)" "--no-init" "--no<Tab>: --no-init"
same "$(comp --q)" "--quiet" "--q<Tab>: --quiet"
same "$(comp -qe 'set mas')" "set mass" "-qe 'set mas<Tab>: the parameter, as at the prompt"
same "$(comp -e "'show mas")" "show mass" "an opening quote is not part of the text"
same "$(comp --eval 'vehicle use ttzero2011-r')" "vehicle use ttzero2011-race" "-e 'vehicle use ...<Tab>: a preset"
same "$(comp "--eval=set plot.terminal p" | sort | tr "\n" " ")" "--eval=set plot.terminal pdf --eval=set plot.terminal png " \
    "--eval=TEXT completes too"
same "$(comp --dump-man c | sort | tr "\n" " ")" "columns commands " "--dump-man c<Tab>: commands, columns"
same "$(comp --dump-man=r)" "--dump-man=results" "--dump-man=r<Tab>: results"
: > my-script.evb
same "$(comp my-s)" "my-script.evb" "a FILE argument completes file names"
mkdir -p "$XDG_DATA_HOME/evbench/vehicles"
echo 'set mass 500' > "$XDG_DATA_HOME/evbench/vehicles/zz-mine.evb"
same "$(comp -e 'vehicle use zz')" "vehicle use zz-mine" "a user preset (\$XDG_DATA_HOME/evbench/vehicles) completes"
done_testing
