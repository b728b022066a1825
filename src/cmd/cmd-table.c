/* The command table, assembled from the commands-*.def lists of each feature area. */
#include "cmd.h"

#define CMD(x) extern const struct cmd_entry cmd_##x##_entry;
#include "commands-base.def"
#include "commands-part1.def"
#include "commands-markov.def"
#include "commands-dte.def"
#include "commands-plot.def"
#include "commands-dash.def"
#include "commands-perf.def"
#include "commands-logs.def"
#include "commands-calib.def"
#undef CMD

const struct cmd_entry *const cmd_table[] = {
#define CMD(x) &cmd_##x##_entry,
#include "commands-base.def"
#include "commands-part1.def"
#include "commands-markov.def"
#include "commands-dte.def"
#include "commands-plot.def"
#include "commands-dash.def"
#include "commands-perf.def"
#include "commands-logs.def"
#include "commands-calib.def"
#undef CMD
};
const size_t cmd_table_len = sizeof cmd_table / sizeof cmd_table[0];
