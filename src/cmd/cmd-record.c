/* record: turn an interactive session into a replayable script. */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "fileio.h"

static int
cmd_record_exec(struct session *s, int argc, char **argv)
{
	struct ev_err err;

	(void)argc;
	if (strcmp(argv[1], "stop") == 0) {
		if (s->record_path == NULL)
			return sess_error(s, "not recording");
		sess_info(s, "recorded %s\n", s->record_path);
		free(s->record_path);
		s->record_path = NULL;
		sb_free(&s->record);
		return 0;
	}
	free(s->record_path);
	sb_free(&s->record);
	sb_printf(&s->record, "# evbench session recorded by `record`; replay with: evbench %s\n",
	    argv[1]);
	if (ev_write_atomic(argv[1], s->record.s, s->record.n, &err) != 0) {
		sb_free(&s->record);
		return sess_error(s, "%s", err.msg);
	}
	s->record_path = xstrdup(argv[1]);
	sess_info(s, "recording to %s (record stop ends it)\n", argv[1]);
	return 0;
}

const struct cmd_entry cmd_record_entry = {
	.name = "record",
	.usage = "FILE|stop",
	.summary = "write each successful command to FILE (a replayable script)",
	.help = "The file is rewritten atomically after every command, so it always holds\n"
	    "a complete script of the session so far.",
	.minargs = 1, .maxargs = 1,
	.complete = { "stop @file" },
	.flags = CMD_NORECORD,
	.exec = cmd_record_exec,
};
