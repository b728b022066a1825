/* Argument helpers shared by commands. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "args.h"

static int
key_allowed(const char *allowed, const char *key)
{
	const char *p = allowed;
	size_t n = strlen(key);

	while (p && *p) {
		size_t len = strcspn(p, "|");

		if (len == n && strncmp(p, key, n) == 0)
			return 1;
		p += len;
		if (*p == '|')
			p++;
	}
	return 0;
}

int
args_parse(struct session *s, int argc, char **argv, const char *allowed,
    struct args *a)
{
	int i;

	memset(a, 0, sizeof *a);
	for (i = 1; i < argc; i++) {
		char *eq = strchr(argv[i], '=');

		if (strcmp(argv[i], "as") == 0) {
			if (i + 1 >= argc)
				return sess_error(s, "\"as\" needs a name: ... as NAME");
			a->as = argv[++i];
			continue;
		}
		if (eq != NULL && eq != argv[i]) {
			*eq = '\0';
			if (!key_allowed(allowed, argv[i])) {
				char *key = argv[i];

				*eq = '=';
				*strchr(argv[i], '=') = '\0';
				sess_error(s, "unknown option \"%s\"; expected one of: %s", key,
				    allowed && *allowed ? allowed : "(none)");
				*eq = '=';
				return -1;
			}
			if (a->nkv == ARGS_MAX)
				return sess_error(s, "too many options");
			a->key[a->nkv] = argv[i];
			a->val[a->nkv] = eq + 1;
			/* "temp=5 degC" as "temp=5degC": a unit word after a bare number. */
			if (i + 1 < argc && units_find(argv[i + 1]) != NULL &&
			    units_parse_number(eq + 1, &(double){0}, NULL) == 0 &&
			    strlen(eq + 1) + strlen(argv[i + 1]) < sizeof a->joined[0]) {
				size_t n1 = strlen(eq + 1);

				memcpy(a->joined[a->nkv], eq + 1, n1);
				strcpy(a->joined[a->nkv] + n1, argv[++i]);
				a->val[a->nkv] = a->joined[a->nkv];
			}
			a->nkv++;
			continue;
		}
		if (a->npos == ARGS_MAX)
			return sess_error(s, "too many arguments");
		a->pos[a->npos++] = argv[i];
	}
	return 0;
}

const char *
args_get(const struct args *a, const char *key)
{
	int i;

	for (i = a->nkv - 1; i >= 0; i--)
		if (strcmp(a->key[i], key) == 0)
			return a->val[i];
	return NULL;
}

int
args_quantity(struct session *s, const struct args *a, int *i, enum ev_quantity q,
    const char *defunit, const char *what, double *si)
{
	struct ev_err err;
	const char *unit = NULL;

	if (*i >= a->npos)
		return sess_error(s, "expected %s", what);
	if (*i + 1 < a->npos && units_find_for(a->pos[*i + 1], q) != NULL)
		unit = a->pos[*i + 1];
	if (units_parse(a->pos[*i], unit, q, defunit, si, &err) != 0)
		return sess_error(s, "%s: %s", what, err.msg);
	*i += unit ? 2 : 1;
	return 0;
}

int
args_opt_quantity(struct session *s, const struct args *a, const char *key,
    enum ev_quantity q, const char *defunit, double *si)
{
	const char *v = args_get(a, key);
	struct ev_err err;

	if (v == NULL)
		return 0;
	if (units_parse(v, NULL, q, defunit, si, &err) != 0)
		return sess_error(s, "%s=%s: %s", key, v, err.msg);
	return 1;
}

int
args_u64(struct session *s, const char *word, const char *what, unsigned long long *v)
{
	char *end;

	errno = 0;
	if (word == NULL || *word == '\0' || *word == '-')
		return sess_error(s, "%s: expected a whole number >= 0, got \"%s\"", what,
		    word ? word : "");
	*v = strtoull(word, &end, 10);
	if (*end != '\0' || errno == ERANGE)
		return sess_error(s, "%s: expected a whole number >= 0, got \"%s\"", what, word);
	return 0;
}

int
args_opt_u64(struct session *s, const struct args *a, const char *key,
    unsigned long long *v)
{
	const char *w = args_get(a, key);

	if (w == NULL)
		return 0;
	return args_u64(s, w, key, v) == 0 ? 1 : -1;
}
