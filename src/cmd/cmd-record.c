/* record: turn an interactive session into a replayable script. */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "script.h"

static int
cmd_record_exec(struct session *s, int argc, char **argv)
{
	(void)argc;
	if (strcmp(argv[1], "stop") == 0) {
		if (s->record_path == NULL)
			return sess_error(s, "not recording");
		sess_info(s, "recorded %s\n", s->record_path);
		script_record_stop(s);
		return 0;
	}
	if (script_record_start(s, argv[1]) != 0)
		return -1;
	sess_info(s, "recording to %s (record stop ends it)\n", argv[1]);
	return 0;
}

const struct cmd_entry cmd_record_entry = {
	.name = "record",
	.usage = "FILE|stop",
	.summary = "write each successful command to FILE (a replayable script)",
	.help = "The file is created with a first comment line, then each command is\n"
	    "appended as it succeeds, so it always holds the session so far; commands run\n"
	    "by a sourced script are noted as comments (# FILE:LINE: command). Recording\n"
	    "into a script that is being run is refused.",
	.minargs = 1, .maxargs = 1,
	.complete = { "stop @file" },
	.flags = CMD_NORECORD,
	.exec = cmd_record_exec,
};
