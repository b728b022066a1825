/* echo, seed, quit: small session commands. */
#include <stdlib.h>
#include <string.h>

#include "args.h"
#include "cmd.h"

static int
cmd_echo_exec(struct session *s, int argc, char **argv)
{
	int i;

	for (i = 1; i < argc; i++)
		sess_out(s, "%s%s", i > 1 ? " " : "", argv[i]);
	sess_out(s, "\n");
	return 0;
}

const struct cmd_entry cmd_echo_entry = {
	.name = "echo",
	.usage = "[TEXT ...]",
	.summary = "print text",
	.minargs = 0, .maxargs = -1,
	.exec = cmd_echo_exec,
};

static int
cmd_seed_exec(struct session *s, int argc, char **argv)
{
	unsigned long long v;

	if (argc == 1) {
		sess_out(s, "%llu\n", (unsigned long long)s->seed);
		return 0;
	}
	if (args_u64(s, argv[1], "seed", &v) != 0)
		return -1;
	s->seed = v;
	ev_rng_seed(&s->rng, s->seed);
	return 0;
}

const struct cmd_entry cmd_seed_entry = {
	.name = "seed",
	.usage = "[N]",
	.summary = "reseed the session's random generator (or print the seed)",
	.help = "Every random draw comes from one generator seeded here (default 1): the\n"
	    "same script and seed give the same numbers on any machine and thread count.\n"
	    "A command that draws a discharge or a study (discharge, dte run, dte study)\n"
	    "takes its own seed from this generator and prints it (seed 1247072105 drawn\n"
	    "from session seed 5): that number, given as seed=N, repeats the draw. The\n"
	    "default Markov model is built from the session seed too, so a repeat needs\n"
	    "the same session seed (or the same markov load FILE). seed alone prints the\n"
	    "session seed.",
	.minargs = 0, .maxargs = 1,
	.exec = cmd_seed_exec,
};

static int
cmd_quit_exec(struct session *s, int argc, char **argv)
{
	unsigned long long v = 0;

	if (argc > 1 && args_u64(s, argv[1], "exit status", &v) != 0)
		return -1;
	s->quit = 1;
	s->exit_code = (int)(v & 255);
	return 0;
}

const struct cmd_entry cmd_quit_entry = {
	.name = "quit",
	.usage = "[STATUS]",
	.summary = "leave the workbench",
	.minargs = 0, .maxargs = 1,
	.flags = CMD_NORECORD,
	.exec = cmd_quit_exec,
};
