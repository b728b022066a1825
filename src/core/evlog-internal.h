/* What the log reader's pieces share: a log format as read from its file. */
#ifndef EV_EVLOG_INTERNAL_H
#define EV_EVLOG_INTERNAL_H

#include "evlog.h"
#include "units.h"

/* Channel slots of a format: time, speed, then the enum log_chan channels. */
#define LF_TIME 0
#define LF_SPEED 1
#define LF_CHAN(c) ((c) + 2)
#define LF_NSLOT (LOG__NCHAN + 2)
#define LF_MAXTERMS 4	/* aux = heater + A/C: summed columns */
#define LF_MAXALT 4	/* alternative spellings of one column */
#define LF_MAXDETECT 8

enum lf_timekind { LT_SECONDS, LT_UNIX, LT_ISO8601, LT_USDATE };

struct lf_slot {
	int nterms;				/* 0: the format has no such column */
	char *alt[LF_MAXTERMS][LF_MAXALT];	/* header cells, any one of which */
	int nalt[LF_MAXTERMS];
	const struct ev_unit *u;		/* NULL: from the header (columns.h) */
	double scale;				/* applied before the unit */
	double sign;				/* -1: negative while discharging */
	int empty_zero;				/* speed.empty=zero: an empty cell is 0 */
};

struct ev_logfmt {
	char *name, *desc, *file;
	char *vehicle;				/* vehicle=PRESET, or NULL */
	char delim;
	int latin1;				/* header bytes are ISO-8859-1 */
	enum lf_timekind timekind;
	struct lf_slot slot[LF_NSLOT];
	char *detect[LF_MAXDETECT];		/* header cells that must be present */
	int ndetect;
};

const char *lf_slot_key(int slot);		/* "time", "speed", "elevation", ... */
enum ev_quantity lf_slot_quantity(int slot);
/* s without leading and trailing white space (cut in place). */
char *lf_trim(char *s);

#endif
