/*
 * The file-writing holes closed in the core: a planted symlink or file at
 * the temporary name cannot redirect or clobber (O_EXCL|O_NOFOLLOW), temporaries
 * are private (0600) with unguessable names, a rewrite keeps the permission bits,
 * a fatal signal's cleanup removes every open temporary, and plot files are only
 * accepted complete.
 */
#include <fcntl.h>
#include <regex.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "fileio.h"
#include "plotscript.h"
#include "tap.h"

static char dir[64];

static char *
in_dir(const char *name)
{
	static char buf[8][256];
	static int k;

	k = (k + 1) % 8;
	snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
	return buf[k];
}

static void
put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	fputs(text, f);
	fclose(f);
}

static int
holds(const char *path, const char *text)
{
	char buf[256] = { 0 };
	FILE *f = fopen(path, "r");
	size_t n;

	if (f == NULL)
		return 0;
	n = fread(buf, 1, sizeof buf - 1, f);
	fclose(f);
	buf[n] = '\0';
	return strcmp(buf, text) == 0;
}

static int
count_tmps(void)
{
	char cmd[128];
	FILE *p;
	int n = -1;

	snprintf(cmd, sizeof cmd, "ls -a %s | grep -c '\\.tmp\\.'", dir);
	p = popen(cmd, "r");
	if (p && fscanf(p, "%d", &n) != 1)
		n = -1;
	if (p)
		pclose(p);
	return n;
}

static void
test_planted(void)
{
	struct ev_err err;
	struct stat st;
	char *victim = in_dir("victim"), *target = in_dir("out.csv");

	put(victim, "precious\n");
	ok(symlink(victim, in_dir("out.csv.tmp.PLANTEDplant")) == 0, "symlink planted at the temporary name");
	ev_atomic_test_name("PLANTEDplant");
	ok(ev_write_atomic(target, "new\n", 4, &err) == 0, "the write goes ahead under another name");
	ok(holds(victim, "precious\n"), "the symlink's target is untouched");
	ok(holds(target, "new\n"), "the target holds what was written");
	ok(lstat(in_dir("out.csv.tmp.PLANTEDplant"), &st) == 0 && S_ISLNK(st.st_mode),
	    "the planted symlink is left as it was (not followed, not removed)");
	unlink(in_dir("out.csv.tmp.PLANTEDplant"));

	put(in_dir("out.csv.tmp.PLANTEDfile0"), "someone else's\n");
	ev_atomic_test_name("PLANTEDfile0");
	ok(ev_write_atomic(target, "newer\n", 6, &err) == 0 && holds(target, "newer\n"),
	    "a planted regular file: written under another name");
	ok(holds(in_dir("out.csv.tmp.PLANTEDfile0"), "someone else's\n"), "the planted file is not truncated");
	unlink(in_dir("out.csv.tmp.PLANTEDfile0"));
	/* Our own link at the target is written through; it stays a link. */
	unlink(target);
	ok(symlink(victim, target) == 0, "our own symlink at the target");
	ok(ev_write_atomic(target, "x\n", 2, &err) == 0 && holds(victim, "x\n"),
	    "written through to the file the link names");
	ok(lstat(target, &st) == 0 && S_ISLNK(st.st_mode), "the link stays a link");
	/* One planted by another user is refused: it would choose the file overwritten. */
	put(victim, "precious\n");
	if (geteuid() == 0 && lchown(target, 65534, 65534) == 0) {
		ok(ev_write_atomic(target, "y\n", 2, &err) != 0 &&
		    strstr(err.msg, "a symbolic link of another user (uid 65534)") != NULL,
		    "another user's link at the target: refused (%s)", err.msg);
		ok(holds(victim, "precious\n") && lstat(target, &st) == 0 && S_ISLNK(st.st_mode),
		    "its target and the link are untouched");
	} else {
		ok(1, "# SKIP another user's link needs root to make");
		ok(1, "# SKIP another user's link needs root to make");
	}
}

static void
test_names_modes(void)
{
	struct ev_atomic a, b;
	struct ev_err err;
	struct stat st;
	regex_t re;
	char *target = in_dir("m.csv");

	regcomp(&re, "/m\\.csv\\.tmp\\.[A-Za-z0-9]{12}$", REG_EXTENDED | REG_NOSUB);
	ok(ev_atomic_open(&a, target, 0, &err) == 0 && ev_atomic_open(&b, target, 0, &err) == 0,
	    "two temporaries for one target");
	ok(regexec(&re, a.tmp, 0, NULL, 0) == 0, "named TARGET.tmp. and 12 random letters (%s)", a.tmp);
	ok(strcmp(a.tmp, b.tmp) != 0, "two temporaries get different names");
	ok(stat(a.tmp, &st) == 0 && (st.st_mode & 0777) == 0600, "a temporary is private (0600) while written");
	ev_atomic_abort(&b);
	ok(ev_atomic_write(&a, "abc", 3, &err) == 0 && ev_atomic_commit(&a, &err) == 0, "committed");
	ok(stat(target, &st) == 0 && (st.st_mode & 0777) == (0666 & ~(mode_t)022),
	    "a new file gets 0666 less the umask");
	chmod(target, 0640);
	ok(ev_write_atomic(target, "d", 1, &err) == 0 && stat(target, &st) == 0 &&
	    (st.st_mode & 0777) == 0640, "a rewrite keeps 0640");
	chmod(target, 0600);
	ok(ev_write_atomic(target, "e", 1, &err) == 0 && stat(target, &st) == 0 &&
	    (st.st_mode & 0777) == 0600, "a rewrite keeps 0600");
	ok(ev_write_atomic(in_dir("nodir/x"), "e", 1, &err) != 0 &&
	    strstr(err.msg, "nodir/x: No such file or directory") != NULL, "a missing folder: %s", err.msg);
	regfree(&re);
	ok(count_tmps() == 0, "no temporaries left");
}

static void
test_complete(void)
{
	static const unsigned char png_end[12] = { 0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82 };
	struct ev_err err;
	FILE *f;

	f = fopen(in_dir("a.png"), "wb");
	fwrite("\x89PNG\r\n\x1a\n", 1, 8, f);
	fwrite(png_end, 1, 12, f);
	fclose(f);
	ok(ps_file_complete(in_dir("a.png"), ".png", &err) == 0, "a PNG ending in IEND is complete");
	truncate(in_dir("a.png"), 19);
	ok(ps_file_complete(in_dir("a.png"), ".png", &err) != 0 &&
	    strcmp(err.msg, "the png file gnuplot wrote is truncated (no IEND chunk); disk full or file size limit?") == 0,
	    "a PNG cut by one byte is refused: %s", err.msg);
	put(in_dir("a.svg"), "<svg>\n</svg>\n\n");
	ok(ps_file_complete(in_dir("a.svg"), ".svg", &err) == 0, "an SVG ending in </svg> is complete");
	put(in_dir("a.svg"), "<svg>\n</sv");
	ok(ps_file_complete(in_dir("a.svg"), ".svg", &err) != 0, "a cut SVG is refused");
	put(in_dir("a.pdf"), "%PDF-1.5\n...\n%%EOF\n");
	ok(ps_file_complete(in_dir("a.pdf"), ".pdf", &err) == 0, "a PDF with %%%%EOF is complete");
	put(in_dir("a.pdf"), "%PDF-1.5\n...\n%%EO");
	ok(ps_file_complete(in_dir("a.pdf"), ".pdf", &err) != 0, "a cut PDF is refused");
	put(in_dir("a.pdf"), "");
	ok(ps_file_complete(in_dir("a.pdf"), ".pdf", &err) != 0 && strcmp(err.msg, "gnuplot wrote nothing") == 0,
	    "an empty file is refused");
}

/* Last: after the cleanup of a fatal signal nothing more is committed. */
static void
test_cleanup(void)
{
	struct ev_atomic a, d;
	struct ev_err err;
	FILE *f;

	f = ev_atomic_fopen(&a, in_dir("shard.dte"), &err);
	ok(f != NULL && ev_atomic_open(&d, in_dir("plot.png"), 1, &err) == 0, "a stream and a plot folder open");
	fputs("half a shard\n", f);
	put(d.tmp, "half a plot");
	ok(count_tmps() == 2, "their temporaries exist");
	ev_atomic_cleanup();	/* what the SIGTERM/SIGHUP handler does */
	ok(count_tmps() == 0, "the signal cleanup removes both");
	ok(ev_atomic_commit(&a, &err) != 0 && strstr(err.msg, "not written (terminating)") != NULL,
	    "a commit after it fails: %s", err.msg);
	ok(access(in_dir("shard.dte"), F_OK) != 0, "no shard file");
	ev_atomic_abort(&d);
	ok(ev_write_atomic(in_dir("late"), "x", 1, &err) != 0 && access(in_dir("late"), F_OK) != 0,
	    "nor any later file");
	ok(count_tmps() == 0, "no temporaries left");
}

int
main(void)
{
	snprintf(dir, sizeof dir, "/tmp/t-security.XXXXXX");
	if (mkdtemp(dir) == NULL)
		return 1;
	umask(022);
	test_planted();
	test_names_modes();
	test_complete();
	test_cleanup();
	{
		char cmd[128];

		snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
		if (system(cmd) != 0)
			return 1;
	}
	return tap_done();
}
