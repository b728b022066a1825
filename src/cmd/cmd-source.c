/* source: run a command script. */
#include "cmd.h"
#include "script.h"

static int
cmd_source_exec(struct session *s, int argc, char **argv)
{
	(void)argc;
	return script_run_file(s, argv[1]);
}

const struct cmd_entry cmd_source_entry = {
	.name = "source",
	.usage = "FILE",
	.summary = "run the commands of a script file",
	.help = "The script stops at its first error, reported as FILE:LINE: message;\n"
	    "results and files made before the error are kept.",
	.minargs = 1, .maxargs = 1,
	.complete = { "@file" },
	.exec = cmd_source_exec,
};
