/* sweep.c — the scenes of a sweep, the state of a run's directory and
 * the runs' summaries joined (sweep.h).  No physics here: each point is a
 * scene read by the conf layer and rendered by the scene writer. */
#include "lbm/sweep.h"
#include "core/ini.h"
#include "core/parse.h"
#include "core/sha256.h"
#include "core/status.h"
#include "core/table.h"
#include "core/tabread.h"
#include "lbm/scene.h"
#include "lbm/sim.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <dirent.h>
#include <unistd.h>

struct axis {
	char *spec;       /* as given */
	char *key;        /* section.key */
	char **val;
	size_t n;
};

struct hct_lbm_sweep {
	char *base, *tool;
	char base_sha[65];
	struct axis *ax;
	size_t nax, npt;
	char **names, **text;
	char id[65];
};

static char *dupstr(const char *s)
{
	char *d = strdup(s);
	if (!d)
		hct_error(HCT_ENOMEM, "no memory for a sweep");
	return d;
}

int hct_lbm_sweep_alloc(struct hct_lbm_sweep **sw, const char *base, const char *tool)
{
	struct hct_lbm_sweep *s = calloc(1, sizeof *s);
	if (!s || !(s->base = strdup(base)) || !(s->tool = strdup(tool))) {
		if (s)
			free(s->base);
		free(s);
		return hct_error(HCT_ENOMEM, "no memory for a sweep");
	}
	s->npt = 1;
	*sw = s;
	return HCT_OK;
}

static void free_strs(char **v, size_t n)
{
	for (size_t i = 0; v && i < n; i++)
		free(v[i]);
	free(v);
}

void hct_lbm_sweep_free(struct hct_lbm_sweep *sw)
{
	if (!sw)
		return;
	for (size_t a = 0; a < sw->nax; a++) {
		free(sw->ax[a].spec);
		free(sw->ax[a].key);
		free_strs(sw->ax[a].val, sw->ax[a].n);
	}
	free(sw->ax);
	if (sw->names)
		free_strs(sw->names, sw->npt);
	if (sw->text)
		free_strs(sw->text, sw->npt);
	free(sw->base);
	free(sw->tool);
	free(sw);
}

static bool name_ok(const char *s, size_t n)
{
	if (n == 0)
		return false;
	for (size_t i = 0; i < n; i++)
		if (!isalnum((unsigned char)s[i]) && s[i] != '_' && s[i] != '-')
			return false;
	return true;
}

/* A range's point as a value: whole numbers without a fraction (the
 * integer keys read them), others in the tables' %.10g. */
static void fmt_point(char *buf, size_t size, double x)
{
	if (x == floor(x) && fabs(x) < 1e15)
		snprintf(buf, size, "%.0f", x);
	else
		snprintf(buf, size, "%.10g", x);
}

static int cmp_str(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The values of text into a; npt points so far, for the bound. */
static int split_values(struct axis *a, const char *spec, const char *text, size_t npt)
{
	if (strchr(text, ':')) {
		struct hct_list l;
		if (hct_list_parse(text, NULL, &l))
			return hct_error_prefix(HCT_EINVAL, "%s: ", spec);
		if ((double)npt * (double)l.n > HCT_LBM_SWEEP_MAX) {
			const size_t n = l.n;  /* hct_list_free clears it */
			hct_list_free(&l);
			return hct_error(HCT_EINVAL, "%s: %zu x %zu points, more than a sweep's %d",
					 spec, npt, n, HCT_LBM_SWEEP_MAX);
		}
		if (!(a->val = calloc(l.n, sizeof *a->val))) {
			hct_list_free(&l);
			return hct_error(HCT_ENOMEM, "no memory for a sweep");
		}
		for (size_t i = 0; i < l.n; i++) {
			char b[64];
			fmt_point(b, sizeof b, l.v[i]);
			if (!(a->val[i] = dupstr(b))) {
				hct_list_free(&l);
				return HCT_ENOMEM;
			}
			a->n = i + 1;
		}
		hct_list_free(&l);
	} else {
		size_t n = 1;
		for (const char *p = text; *p; p++)
			n += *p == ',';
		if ((double)npt * (double)n > HCT_LBM_SWEEP_MAX)
			return hct_error(HCT_EINVAL, "%s: %zu x %zu points, more than a sweep's %d",
					 spec, npt, n, HCT_LBM_SWEEP_MAX);
		if (!(a->val = calloc(n, sizeof *a->val)))
			return hct_error(HCT_ENOMEM, "no memory for a sweep");
		const char *p = text;
		for (size_t i = 0; i < n; i++) {
			size_t len = strcspn(p, ",");
			if (len == 0)
				return hct_error(HCT_EINVAL, "%s: empty value (item %zu)", spec, i + 1);
			if (!(a->val[i] = malloc(len + 1)))
				return hct_error(HCT_ENOMEM, "no memory for a sweep");
			memcpy(a->val[i], p, len);
			a->val[i][len] = '\0';
			a->n = i + 1;
			p += len + (p[len] == ',');
		}
	}
	for (size_t i = 0; i < a->n; i++)
		for (const char *p = a->val[i]; *p; p++)
			if (isspace((unsigned char)*p) || *p == '#' || *p == ';')
				return hct_error(HCT_EINVAL, "%s: '%s': a swept value holds no blank, "
						 "'#' or ';'", spec, a->val[i]);
	char **sorted = malloc(a->n * sizeof *sorted);
	if (!sorted)
		return hct_error(HCT_ENOMEM, "no memory for a sweep");
	memcpy(sorted, a->val, a->n * sizeof *sorted);
	qsort(sorted, a->n, sizeof *sorted, cmp_str);
	int st = HCT_OK;
	for (size_t i = 1; i < a->n && !st; i++)
		if (strcmp(sorted[i - 1], sorted[i]) == 0)
			st = hct_error(HCT_EINVAL, "%s: the value '%s' is given twice", spec, sorted[i]);
	free(sorted);
	return st;
}

int hct_lbm_sweep_add(struct hct_lbm_sweep *sw, const char *spec)
{
	const char *eq = strchr(spec, '='), *dot = strchr(spec, '.');
	if (!eq || !dot || dot > eq || !name_ok(spec, (size_t)(dot - spec)) ||
	    !name_ok(dot + 1, (size_t)(eq - dot - 1)))
		return hct_error(HCT_EINVAL, "'%s': expected SECTION.KEY=VALUES (a list a,b,c, a "
				 "range START:STOP:N[:log], or one value)", spec);
	if (!eq[1])
		return hct_error(HCT_EINVAL, "%s: no value", spec);
	for (size_t a = 0; a < sw->nax; a++)
		if (strlen(sw->ax[a].key) == (size_t)(eq - spec) &&
		    strncmp(sw->ax[a].key, spec, (size_t)(eq - spec)) == 0)
			return hct_error(HCT_EINVAL, "%s: the key is swept twice (first by %s)", spec,
					 sw->ax[a].spec);
	struct axis *ax = realloc(sw->ax, (sw->nax + 1) * sizeof *ax);
	if (!ax)
		return hct_error(HCT_ENOMEM, "no memory for a sweep");
	sw->ax = ax;
	struct axis *a = &ax[sw->nax];
	memset(a, 0, sizeof *a);
	int st = HCT_ENOMEM;
	if (!(a->spec = dupstr(spec)) || !(a->key = malloc((size_t)(eq - spec) + 1)))
		goto fail;
	memcpy(a->key, spec, (size_t)(eq - spec));
	a->key[eq - spec] = '\0';
	if ((st = split_values(a, spec, eq + 1, sw->npt)))
		goto fail;
	sw->npt *= a->n;
	sw->nax++;
	return HCT_OK;
fail:
	if (st == HCT_ENOMEM && !*hct_errmsg())
		hct_error(HCT_ENOMEM, "no memory for a sweep");
	free(a->spec);
	free(a->key);
	free_strs(a->val, a->n);
	return st;
}

size_t hct_lbm_sweep_count(const struct hct_lbm_sweep *sw)
{
	return sw->names ? sw->npt : 0;
}

const char *hct_lbm_sweep_name(const struct hct_lbm_sweep *sw, size_t i)
{
	return sw->names[i];
}

const char *hct_lbm_sweep_scene(const struct hct_lbm_sweep *sw, size_t i)
{
	return sw->text[i];
}

const char *hct_lbm_sweep_id(const struct hct_lbm_sweep *sw)
{
	return sw->id;
}

/* The index of point i along axis a (the first axis slowest). */
static size_t digit(const struct hct_lbm_sweep *sw, size_t i, size_t a)
{
	size_t stride = 1;
	for (size_t b = a + 1; b < sw->nax; b++)
		stride *= sw->ax[b].n;
	return i / stride % sw->ax[a].n;
}

/* "key=v, key=v" of point i, for messages and the scene's comment. */
static void point_values(const struct hct_lbm_sweep *sw, size_t i, char *buf, size_t size,
			 const char *sep)
{
	size_t len = 0;
	buf[0] = '\0';
	for (size_t a = 0; a < sw->nax && len < size; a++) {
		int n = snprintf(buf + len, size - len, "%s%s=%s", a ? sep : "", sw->ax[a].key,
				 sw->ax[a].val[digit(sw, i, a)]);
		if (n < 0)
			break;
		len += (size_t)n;
	}
}

/* The scene of point i, read and checked, into *sc. */
static int point_scene(const struct hct_lbm_sweep *sw, size_t i, struct hct_lbm_scene *sc)
{
	struct hct_ini *ini;
	int st = hct_ini_alloc(&ini);
	if (!st)
		st = hct_ini_read_file(ini, sw->base);
	for (size_t a = 0; a < sw->nax && !st; a++) {
		const struct axis *x = &sw->ax[a];
		size_t len = strlen(x->key) + strlen(x->val[digit(sw, i, a)]) + 2;
		char *as = malloc(len);
		if (!as) {
			st = hct_error(HCT_ENOMEM, "no memory for a sweep");
			break;
		}
		snprintf(as, len, "%s=%s", x->key, x->val[digit(sw, i, a)]);
		st = hct_ini_override(ini, as);
		free(as);
	}
	if (!st)
		st = hct_lbm_scene_from_ini(ini, sw->base, sc);
	if (!st)
		st = hct_lbm_scene_check_ini(ini, sc);
	if (!st)
		st = hct_lbm_sim_check_placement(sc);
	if (!st && sc->has_checkpoint && sc->checkpoint.file[0] == '/')
		st = hct_ini_error(ini, "checkpoint", "file", HCT_EINVAL,
				   "'%s': the runs of a sweep need checkpoints of their own (a "
				   "name relative to each run's directory)", sc->checkpoint.file);
	hct_ini_free(ini);
	return st;
}

static void sanitize(char *s)
{
	for (; *s; s++)
		if (!isalnum((unsigned char)*s) && *s != '.' && *s != '+' && *s != '-')
			*s = '_';
}

/* The directory names (sweep.h). */
static int make_names(struct hct_lbm_sweep *sw)
{
	bool distinct = true;
	for (size_t i = 0; i < sw->npt; i++) {
		char buf[512];
		size_t len = 0;
		buf[0] = '\0';
		for (size_t a = 0; a < sw->nax; a++) {
			const struct axis *x = &sw->ax[a];
			if (x->n < 2)
				continue;
			const char *key = strchr(x->key, '.') + 1;
			for (size_t b = 0; b < sw->nax; b++)
				if (b != a && sw->ax[b].n > 1 &&
				    strcmp(strchr(sw->ax[b].key, '.') + 1, key) == 0)
					key = x->key;
			char part[300], val[200];
			snprintf(val, sizeof val, "%s", x->val[digit(sw, i, a)]);
			sanitize(val);
			snprintf(part, sizeof part, "%s=%s", key, val);
			int n = snprintf(buf + len, sizeof buf - len, "%s%s", len ? "_" : "", part);
			if (n < 0 || (size_t)n >= sizeof buf - len || len + (size_t)n > 200) {
				distinct = false;
				break;
			}
			len += (size_t)n;
		}
		if (!len)
			snprintf(buf, sizeof buf, "run");
		if (!(sw->names[i] = dupstr(buf)))
			return HCT_ENOMEM;
	}
	if (distinct) {
		char **sorted = malloc(sw->npt * sizeof *sorted);
		if (!sorted)
			return hct_error(HCT_ENOMEM, "no memory for a sweep");
		memcpy(sorted, sw->names, sw->npt * sizeof *sorted);
		qsort(sorted, sw->npt, sizeof *sorted, cmp_str);
		for (size_t i = 1; i < sw->npt && distinct; i++)
			distinct = strcmp(sorted[i - 1], sorted[i]) != 0;
		free(sorted);
	}
	if (distinct)
		return HCT_OK;
	int width = 4;
	while (width < 6 && (double)sw->npt > pow(10.0, width))
		width++;
	for (size_t i = 0; i < sw->npt; i++) {
		char buf[32];
		snprintf(buf, sizeof buf, "run%0*zu", width, i);
		free(sw->names[i]);
		if (!(sw->names[i] = dupstr(buf)))
			return HCT_ENOMEM;
	}
	return HCT_OK;
}

/* Point i's scene file: the comment lines, then the scene whole. */
static int render_point(struct hct_lbm_sweep *sw, size_t i, struct hct_lbm_scene *sc)
{
	char *buf = NULL, vals[2048];
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	if (!f)
		return hct_error(HCT_ENOMEM, "no memory for a sweep's scene");
	point_values(sw, i, vals, sizeof vals, ", ");
	fprintf(f, "# %s: run %zu of %zu of a sweep (%s --sweep), the scene whole\n",
		sw->names[i], i + 1, sw->npt, sw->tool);
	fprintf(f, "# base: %s (sha256 %s)\n", sw->base, sw->base_sha);
	fprintf(f, "# values: %s\n", sw->nax ? vals : "(none)");
	const bool added = !sc->has_checkpoint;
	if (added) {
		sc->has_checkpoint = true;
		sc->checkpoint = hct_lbm_ckpt_opts_default();
		sc->checkpoint.seconds = 600.0;
		sc->checkpoint.final = true;
		fprintf(f, "# [checkpoint]: added by the sweep (the base has none), so that an "
			"interrupted run resumes and a finished one can be extended\n");
	}
	fprintf(f, "\n");
	int st = hct_lbm_scene_write(sc, 0, f);
	if (fclose(f) != 0 && !st)
		st = hct_error(HCT_ENOMEM, "no memory for a sweep's scene");
	if (st) {
		free(buf);
		return st;
	}
	sw->text[i] = buf;
	return HCT_OK;
}

int hct_lbm_sweep_expand(struct hct_lbm_sweep *sw)
{
	int st;
	if (sw->names)
		return HCT_OK;
	if ((st = hct_sha256_file(sw->base, sw->base_sha)))
		return st;
	if (!(sw->names = calloc(sw->npt, sizeof *sw->names)) ||
	    !(sw->text = calloc(sw->npt, sizeof *sw->text))) {
		st = hct_error(HCT_ENOMEM, "no memory for a sweep of %zu runs", sw->npt);
		goto fail;
	}
	if ((st = make_names(sw)))
		goto fail;
	/* The description: the base file's content and the keys' values. */
	struct hct_sha256 id;
	hct_sha256_init(&id);
	hct_sha256_update(&id, sw->base_sha, 64);
	for (size_t a = 0; a < sw->nax; a++) {
		hct_sha256_update(&id, "\n", 1);
		hct_sha256_update(&id, sw->ax[a].key, strlen(sw->ax[a].key) + 1);
		for (size_t k = 0; k < sw->ax[a].n; k++)
			hct_sha256_update(&id, sw->ax[a].val[k], strlen(sw->ax[a].val[k]) + 1);
	}
	for (size_t i = 0; i < sw->npt; i++) {
		struct hct_lbm_scene sc;
		if ((st = point_scene(sw, i, &sc))) {
			if (sw->nax) {
				char vals[2048];
				point_values(sw, i, vals, sizeof vals, " ");
				hct_error_prefix(st, "%s: ", vals);
			}
			goto fail;
		}
		if ((st = render_point(sw, i, &sc)))
			goto fail;
	}
	hct_sha256_hex(&id, sw->id);
	return HCT_OK;
fail:
	free_strs(sw->names, sw->npt);
	free_strs(sw->text, sw->npt);
	sw->names = sw->text = NULL;
	return st;
}

/* ---- files ---- */

static int join(char *buf, size_t size, const char *dir, const char *name)
{
	int n = snprintf(buf, size, "%s/%s", dir, name);
	if (n < 0 || (size_t)n >= size)
		return hct_error(HCT_EINVAL, "%.60s.../%.60s: path longer than %zu bytes", dir, name,
				 size - 1);
	return HCT_OK;
}

/* text written whole to path: PATH.tmp.PID, renamed over path; flushed
 * to the disk before the rename when durable (a summary, the mark of a
 * finished run; not every scene of a large sweep, which a rerun checks
 * instead). */
static int write_whole(const char *path, const char *text, size_t len, bool durable)
{
	char tmp[1200];
	int n = snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
	if (n < 0 || (size_t)n >= sizeof tmp)
		return hct_error(HCT_EINVAL, "%.60s...: path too long", path);
	FILE *f = fopen(tmp, "w");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot create: %s", tmp, strerror(errno));
	bool ok = fwrite(text, 1, len, f) == len && fflush(f) == 0 &&
		  (!durable || fsync(fileno(f)) == 0);
	if (fclose(f) != 0)
		ok = false;
	if (!ok || rename(tmp, path) != 0) {
		int e = errno;
		unlink(tmp);
		return hct_error(HCT_EIO, "%s: write error: %s", path, strerror(e));
	}
	return HCT_OK;
}

static int make_dir(const char *dir)
{
	struct stat sb;
	if (stat(dir, &sb) == 0)
		return S_ISDIR(sb.st_mode) ? HCT_OK
					   : hct_error(HCT_EINVAL, "%s: exists and is not a directory",
						       dir);
	if (mkdir(dir, 0777) != 0 && errno != EEXIST)
		return hct_error(HCT_EIO, "%s: cannot create the directory: %s", dir,
				 strerror(errno));
	return HCT_OK;
}

/* The value of the comment line "# KEY = VALUE" in the file at path, or
 * "" (HCT_OK) when there is none; HCT_EIO when unreadable. */
static int comment_value(const char *path, const char *key, char *out, size_t size)
{
	FILE *f = fopen(path, "r");
	char line[4096];
	size_t kl = strlen(key);
	out[0] = '\0';
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	while (fgets(line, sizeof line, f)) {
		if (line[0] != '#')
			break;
		if (strncmp(line + 2, key, kl) == 0 && strncmp(line + 2 + kl, " = ", 3) == 0) {
			snprintf(out, size, "%.*s", (int)strcspn(line + 5 + kl, " \n"),
				 line + 5 + kl);
			break;
		}
	}
	fclose(f);
	return HCT_OK;
}

static bool dir_empty(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	bool empty = true;
	if (!d)
		return false;
	while (empty && (e = readdir(d)))
		empty = strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0;
	closedir(d);
	return empty;
}

static int write_runs_table(const struct hct_lbm_sweep *sw, const char *path)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	if (!f)
		return hct_error(HCT_ENOMEM, "no memory for sweep.tsv");
	fprintf(f, "# %s %s: a sweep of %zu runs of %s (sha256 %s), one directory each\n",
		sw->tool, HCT_VERSION, sw->npt, sw->base, sw->base_sha);
	fprintf(f, "# sweep:");
	for (size_t a = 0; a < sw->nax; a++)
		fprintf(f, " -s %s", sw->ax[a].spec);
	fprintf(f, "%s\n", sw->nax ? "" : " (no key)");
	fprintf(f, "# sweep sha256 = %s (of the base file and the keys' values)\n", sw->id);
	fprintf(f, "# run");
	for (size_t a = 0; a < sw->nax; a++)
		fprintf(f, "\t%s", sw->ax[a].key);
	fprintf(f, "\n");
	for (size_t i = 0; i < sw->npt; i++) {
		fprintf(f, "%s", sw->names[i]);
		for (size_t a = 0; a < sw->nax; a++)
			fprintf(f, "\t%s", sw->ax[a].val[digit(sw, i, a)]);
		fprintf(f, "\n");
	}
	if (fclose(f) != 0) {
		free(buf);
		return hct_error(HCT_ENOMEM, "no memory for sweep.tsv");
	}
	int st = write_whole(path, buf, len, true);
	free(buf);
	return st;
}

/* text past its leading comment and blank lines */
static const char *body(const char *text)
{
	while (*text == '#' || *text == '\n') {
		const char *nl = strchr(text, '\n');
		if (!nl)
			return text + strlen(text);
		text = nl + 1;
	}
	return text;
}

/* The file at path whole in *out (NUL-terminated; free it). */
static int read_text(const char *path, char **out)
{
	char *buf = NULL;
	size_t cap = 0, len = 0, n;
	FILE *f = fopen(path, "r");
	*out = NULL;
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	do {
		if (len + 4096 + 1 > cap) {
			char *b = realloc(buf, cap = 2 * cap + 8192);
			if (!b) {
				free(buf);
				fclose(f);
				return hct_error(HCT_ENOMEM, "no memory");
			}
			buf = b;
		}
		n = fread(buf + len, 1, 4096, f);
		len += n;
	} while (n > 0);
	bool err = ferror(f);
	fclose(f);
	buf[len] = '\0';
	if (err) {
		free(buf);
		return hct_error(HCT_EIO, "%s: read error", path);
	}
	*out = buf;
	return HCT_OK;
}

/* The length of the line at s, without its newline. */
static size_t line_len(const char *s)
{
	return strcspn(s, "\n");
}

/* Whether line a (length la) of an earlier sweep's scene and line b of
 * this sweep's differ only as sweeps made before and after the added
 * [checkpoint] wrote its final one do: "final = no", then "final = yes"
 * (a base's own [checkpoint] is rendered alike by both). */
static bool final_upgrade(bool in_ckpt, const char *a, size_t la, const char *b, size_t lb)
{
	static const char no[] = "final = no", yes[] = "final = yes";
	return in_ckpt && la == strlen(no) && strncmp(a, no, la) == 0 && lb == strlen(yes) &&
	       strncmp(b, yes, lb) == 0;
}

/* Whether the line at a opens a section, and which: *in_run, *in_ckpt. */
static void section_of(const char *a, size_t la, bool *in_run, bool *in_ckpt)
{
	if (*a != '[')
		return;
	*in_run = la == 5 && strncmp(a, "[run]", 5) == 0;
	*in_ckpt = la == 12 && strncmp(a, "[checkpoint]", 12) == 0;
}

/* The scene at path (a run's, written by an earlier sweep) against this
 * sweep's text for the run: HCT_OK, *changed when they differ, when they
 * differ at most in [run] steps (not fewer), rel_err, min_strain and tol
 * (min_strain added or dropped too; and in the
 * added [checkpoint]'s final, which alone changes nothing); else
 * HCT_EINVAL naming the file, its line and what may not change. */
static int extension_of(const char *path, const char *text, bool *changed)
{
	char *buf;
	int st = read_text(path, &buf);
	if (st)
		return st;
	const char *a = body(buf), *b = body(text);
	long line = 1;
	for (const char *c = buf; c < a; c++)
		line += *c == '\n';
	bool in_run = false, in_ckpt = false;
	*changed = false;
	while (*a || *b) {
		const size_t la = line_len(a), lb = line_len(b);
		section_of(a, la, &in_run, &in_ckpt);
		/* A key rendered only when given, on one side: added or dropped. */
		const bool oa = in_run && hct_lbm_scene_optional(a);
		const bool ob = in_run && hct_lbm_scene_optional(b);
		if (oa != ob) {
			*changed = true;
			if (oa) {
				a += la + (a[la] == '\n');
				line++;
			} else {
				b += lb + (b[lb] == '\n');
			}
			continue;
		}
		if ((la != lb || strncmp(a, b, la) != 0) && !final_upgrade(in_ckpt, a, la, b, lb)) {
			const size_t k = in_run ? hct_lbm_scene_extensible(a) : 0;
			if (!k || k != hct_lbm_scene_extensible(b) || strncmp(a, b, k) != 0) {
				st = hct_error(HCT_EINVAL, "%s:%ld: '%.*s' against this sweep's '%.*s': "
					       "an extension changes only [run] steps (not fewer), "
					       "rel_err, min_strain and tol", path, line, (int)la, a,
					       (int)lb, b);
				break;
			}
			if (k == strlen("steps = ") && strtoll(b + k, NULL, 10) <
							    strtoll(a + k, NULL, 10)) {
				st = hct_error(HCT_EINVAL, "%s:%ld: steps = %.*s, this sweep's %.*s: "
					       "an extension runs longer, never shorter", path, line,
					       (int)(la - k), a + k, (int)(lb - k), b + k);
				break;
			}
			*changed = true;
		}
		a += la + (a[la] == '\n');
		b += lb + (b[lb] == '\n');
		line++;
	}
	free(buf);
	return st;
}

/* The scene at path is the sweep's text but for its comment lines (and
 * an earlier sweep's final = no, see final_upgrade): HCT_OK, else
 * HCT_EINVAL naming it. */
static int same_scene(const char *path, const char *text)
{
	bool changed;
	int st = extension_of(path, text, &changed);
	if (st == HCT_EINVAL || (!st && changed))
		st = hct_error(HCT_EINVAL, "%s: not the scene this sweep has for the run (edited, "
			       "or damaged): remove it, and the same sweep writes it again", path);
	return st;
}

/* DIR holds another sweep of the same runs: each scene replaced by this
 * sweep's where they differ (extension_of), the run's summary removed so
 * that --resume continues it from its checkpoint, then sweep.tsv.  Every
 * run is checked before anything is changed. */
static int extend(const struct hct_lbm_sweep *sw, const char *dir, const char *table,
		  size_t *kept, size_t *extended)
{
	char rd[1100], sp[1100];
	struct stat sb;
	int st;
	for (int pass = 0; pass < 2; pass++)
		for (size_t i = 0; i < sw->npt; i++) {
			bool changed;
			if ((st = join(rd, sizeof rd, dir, sw->names[i])) ||
			    (st = join(sp, sizeof sp, rd, "scene")))
				return st;
			if (stat(sp, &sb) != 0)
				return hct_error(HCT_EINVAL, "%s: no run %s (%s missing): an extension "
						 "has the runs of the sweep it extends", dir,
						 sw->names[i], sp);
			if ((st = extension_of(sp, sw->text[i], &changed)))
				return st;
			if (pass == 0)
				continue;
			if (!changed) {
				(*kept)++;
				continue;
			}
			if ((st = join(sp, sizeof sp, rd, "summary.tsv")))
				return st;
			if (unlink(sp) != 0 && errno != ENOENT)
				return hct_error(HCT_EIO, "%s: cannot remove: %s", sp, strerror(errno));
			if ((st = join(sp, sizeof sp, rd, "scene")) ||
			    (st = write_whole(sp, sw->text[i], strlen(sw->text[i]), true)))
				return st;
			(*extended)++;
		}
	return write_runs_table(sw, table);
}

int hct_lbm_sweep_write(const struct hct_lbm_sweep *sw, const char *dir, bool extending,
			size_t *kept, size_t *extended)
{
	char path[1100], id[80];
	struct stat sb;
	int st;
	*kept = *extended = 0;
	if (!sw->names)
		return hct_error(HCT_EINVAL, "the sweep is not expanded");
	if ((st = join(path, sizeof path, dir, "sweep.tsv")))
		return st;
	if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode) && stat(path, &sb) == 0) {
		if ((st = comment_value(path, "sweep sha256", id, sizeof id)))
			return st;
		if (strcmp(id, sw->id) != 0 && extending)
			return extend(sw, dir, path, kept, extended);
		if (strcmp(id, sw->id) != 0)
			return hct_error(HCT_EINVAL, "%s: holds another sweep (%s: sweep sha256 %s, "
					 "this one's %s): give another output directory, remove "
					 "it, or --extend it when only [run] steps, rel_err, "
					 "min_strain or tol differ", dir, path, *id ? id : "missing",
					 sw->id);
	} else {
		if (extending)
			return hct_error(HCT_EINVAL, "%s: no sweep to extend (no %s)", dir, path);
		if (stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode) && !dir_empty(dir))
			return hct_error(HCT_EINVAL, "%s: not empty, and no sweep's (no sweep.tsv): "
					 "give a new or empty output directory", dir);
		if ((st = make_dir(dir)) || (st = write_runs_table(sw, path)))
			return st;
	}
	for (size_t i = 0; i < sw->npt; i++) {
		char rd[1100], sp[1100];
		if ((st = join(rd, sizeof rd, dir, sw->names[i])) ||
		    (st = join(sp, sizeof sp, rd, "scene")) || (st = make_dir(rd)))
			return st;
		if (stat(sp, &sb) == 0) {
			if ((st = same_scene(sp, sw->text[i])))
				return st;
			(*kept)++;
			continue;
		}
		if ((st = write_whole(sp, sw->text[i], strlen(sw->text[i]), false)))
			return st;
	}
	return HCT_OK;
}

/* ---- a run's directory ---- */

int hct_lbm_summary_state(const char *path, enum hct_lbm_run_state *state, char sha[65])
{
	char line[256];
	struct stat sb;
	sha[0] = '\0';
	*state = HCT_LBM_RUN_NONE;
	if (stat(path, &sb) != 0)
		return errno == ENOENT ? HCT_OK
				       : hct_error(HCT_EIO, "%s: %s", path, strerror(errno));
	*state = HCT_LBM_RUN_PARTIAL;
	FILE *f = fopen(path, "r");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	int last = EOF, c;
	while ((c = getc(f)) != EOF)
		last = c;
	bool err = ferror(f);
	fclose(f);
	if (err)
		return hct_error(HCT_EIO, "%s: read error", path);
	if (last != '\n')
		return HCT_OK;
	char h[80];
	int st = comment_value(path, "scene: sha256", h, sizeof h);
	if (st)
		return st;
	if (strlen(h) != 64)
		return HCT_OK;
	struct hct_tabread t;
	if (hct_tabread_file(path, &t)) {
		hct_error_clear();
		return HCT_OK;
	}
	const size_t rows = t.nrow;
	hct_tabread_free(&t);
	if (rows < 1)
		return HCT_OK;
	snprintf(line, sizeof line, "%s", h);
	memcpy(sha, line, 65);
	*state = HCT_LBM_RUN_DONE;
	return HCT_OK;
}

int hct_lbm_summary_write(const struct hct_lbm_sim *s, const struct hct_lbm_result *r,
			  const char *dir, const char *tool)
{
	char path[1100], *buf = NULL;
	size_t len = 0;
	int st;
	if ((st = join(path, sizeof path, dir, "summary.tsv")))
		return st;
	FILE *f = open_memstream(&buf, &len);
	if (!f)
		return hct_error(HCT_ENOMEM, "no memory for the summary");
	st = hct_lbm_sim_summary(s, r, f, tool);
	if (fclose(f) != 0 && !st)
		st = hct_error(HCT_ENOMEM, "no memory for the summary");
	if (!st)
		st = write_whole(path, buf, len, true);
	free(buf);
	return st;
}

/* ---- --collect ---- */

struct named {
	const char *name;
	size_t row;
};

static int cmp_named(const void *a, const void *b)
{
	return strcmp(((const struct named *)a)->name, ((const struct named *)b)->name);
}

struct runs {               /* a sweep.tsv */
	char *dir;              /* the sweep's directory */
	char *line;             /* its "# sweep: ..." line */
	size_t nkey, nrun;
	char **keys;            /* nkey */
	char **cells;           /* nrun x (1 + nkey): name, values */
	bool *seen;             /* nrun */
	struct named *byname;   /* the rows by name, sorted */
};

struct run {                /* a summary read */
	char *path;
	struct hct_tabread t;
	char **com;             /* its comment lines but the column line */
	size_t ncom;
	char sha[65];
	long sw;                /* its sweep (index), or -1 */
	size_t at;              /* its row there */
};

static void runs_free(struct runs *r)
{
	free(r->dir);
	free(r->line);
	free_strs(r->keys, r->nkey);
	free_strs(r->cells, r->nrun * (1 + r->nkey));
	free(r->seen);
	free(r->byname);
}

static void strip_nl(char *s)
{
	s[strcspn(s, "\n")] = '\0';
}

/* Split s at tabs into at most n fields; the count. */
static size_t split_tabs(char *s, char **f, size_t n)
{
	size_t k = 0;
	while (k < n) {
		f[k++] = s;
		char *t = strchr(s, '\t');
		if (!t)
			break;
		*t = '\0';
		s = t + 1;
	}
	return k;
}

static int runs_read(const char *dir, const char *path, struct runs *r)
{
	char line[8192];
	memset(r, 0, sizeof *r);
	FILE *f = fopen(path, "r");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	int st = HCT_OK;
	long ln = 0;
	size_t cap = 0;
	if (!(r->dir = dupstr(dir))) {
		fclose(f);
		return HCT_ENOMEM;
	}
	char prev[8192] = "";
	while (fgets(line, sizeof line, f)) {
		ln++;
		strip_nl(line);
		if (line[0] == '#') {
			if (strncmp(line, "# sweep: ", 9) == 0 && !r->line && !(r->line = dupstr(line))) {
				st = HCT_ENOMEM;
				break;
			}
			snprintf(prev, sizeof prev, "%s", line);
			continue;
		}
		if (!r->keys) {
			/* the column line: "# run\tKEY..." */
			char *fl[256];
			if (strncmp(prev, "# run", 5) != 0) {
				st = hct_error(HCT_ESYNTAX, "%s:%ld: no column line '# run ...' before "
					       "the rows", path, ln);
				break;
			}
			size_t n = split_tabs(prev + 5, fl, 256);
			r->nkey = n - 1;
			if (!(r->keys = calloc(n, sizeof *r->keys))) {
				st = hct_error(HCT_ENOMEM, "no memory");
				break;
			}
			for (size_t k = 0; k < r->nkey; k++)
				if (!(r->keys[k] = dupstr(fl[k + 1]))) {
					st = HCT_ENOMEM;
					break;
				}
			if (st)
				break;
		}
		char *fl[257];
		size_t n = split_tabs(line, fl, r->nkey + 2);
		if (n != r->nkey + 1) {
			st = hct_error(HCT_ESYNTAX, "%s:%ld: %zu fields, the column line has %zu", path,
				       ln, n, r->nkey + 1);
			break;
		}
		if (r->nrun == cap) {
			cap = cap ? 2 * cap : 16;
			char **c = realloc(r->cells, cap * (1 + r->nkey) * sizeof *c);
			bool *s = realloc(r->seen, cap * sizeof *s);
			if (c)
				r->cells = c;
			if (s)
				r->seen = s;
			if (!c || !s) {
				st = hct_error(HCT_ENOMEM, "no memory");
				break;
			}
		}
		for (size_t k = 0; k <= r->nkey; k++)
			r->cells[r->nrun * (1 + r->nkey) + k] = NULL;
		r->seen[r->nrun] = false;
		r->nrun++;
		for (size_t k = 0; k <= r->nkey; k++)
			if (!(r->cells[(r->nrun - 1) * (1 + r->nkey) + k] = dupstr(fl[k]))) {
				st = HCT_ENOMEM;
				break;
			}
		if (st)
			break;
	}
	fclose(f);
	if (!st && !r->keys)
		st = hct_error(HCT_ESYNTAX, "%s: no runs", path);
	if (!st && !(r->byname = malloc((r->nrun + 1) * sizeof *r->byname)))
		st = hct_error(HCT_ENOMEM, "no memory");
	if (!st) {
		for (size_t i = 0; i < r->nrun; i++) {
			r->byname[i].name = r->cells[i * (1 + r->nkey)];
			r->byname[i].row = i;
		}
		qsort(r->byname, r->nrun, sizeof *r->byname, cmp_named);
	}
	if (st)
		runs_free(r);
	return st;
}

struct collect {
	struct runs *sw;
	size_t nsw;
	struct run *run;
	size_t nrun;
	struct hct_lbm_collect_notes *notes;
};

static int note(struct collect *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int note(struct collect *c, const char *fmt, ...)
{
	char buf[1300];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	char **m = realloc(c->notes->missing, (c->notes->nmissing + 1) * sizeof *m);
	if (!m)
		return hct_error(HCT_ENOMEM, "no memory");
	c->notes->missing = m;
	if (!(m[c->notes->nmissing] = dupstr(buf)))
		return HCT_ENOMEM;
	c->notes->nmissing++;
	return HCT_OK;
}

void hct_lbm_collect_notes_free(struct hct_lbm_collect_notes *n)
{
	free_strs(n->missing, n->nmissing);
	n->missing = NULL;
	n->nmissing = 0;
}

/* dirname of p into buf ("." when p has no '/'). */
static void parent(const char *p, char *buf, size_t size)
{
	const char *s = strrchr(p, '/');
	if (!s)
		snprintf(buf, size, ".");
	else if (s == p)
		snprintf(buf, size, "/");
	else
		snprintf(buf, size, "%.*s", (int)(s - p), p);
}

/* The sweep (sweep.tsv) of the runs' directory dir, read once; NULL
 * when there is none. */
static int find_sweep(struct collect *c, const char *dir, struct runs **out)
{
	char path[1100];
	struct stat sb;
	*out = NULL;
	for (size_t k = 0; k < c->nsw; k++)
		if (strcmp(c->sw[k].dir, dir) == 0) {
			*out = &c->sw[k];
			return HCT_OK;
		}
	if (join(path, sizeof path, dir, "sweep.tsv") || stat(path, &sb) != 0) {
		hct_error_clear();
		return HCT_OK;
	}
	struct runs *s = realloc(c->sw, (c->nsw + 1) * sizeof *s);
	if (!s)
		return hct_error(HCT_ENOMEM, "no memory");
	c->sw = s;
	int st = runs_read(dir, path, &s[c->nsw]);
	if (st)
		return st;
	*out = &s[c->nsw++];
	return HCT_OK;
}

static int read_comments(struct run *r)
{
	FILE *f = fopen(r->path, "r");
	char line[8192];
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", r->path, strerror(errno));
	int st = HCT_OK;
	while (fgets(line, sizeof line, f) && line[0] == '#') {
		strip_nl(line);
		char **m = realloc(r->com, (r->ncom + 1) * sizeof *m);
		if (!m || !(m[r->ncom] = dupstr(line))) {
			if (m)
				r->com = m;
			st = hct_error(HCT_ENOMEM, "no memory");
			break;
		}
		r->com = m;
		r->ncom++;
	}
	fclose(f);
	if (!st && r->ncom) {   /* the column line is the table's */
		free(r->com[--r->ncom]);
	}
	return st;
}

/* One summary: read it, or note it missing. */
static int add_summary(struct collect *c, const char *path)
{
	char rundir[1100], sdir[1100], sha[65];
	enum hct_lbm_run_state state;
	struct runs *sw;
	int st;
	parent(path, rundir, sizeof rundir);
	parent(rundir, sdir, sizeof sdir);
	const char *name = strrchr(rundir, '/') ? strrchr(rundir, '/') + 1 : rundir;
	if ((st = find_sweep(c, sdir, &sw)))
		return st;
	size_t at = 0;
	if (sw) {
		const struct named key = {name, 0};
		const struct named *hit = bsearch(&key, sw->byname, sw->nrun, sizeof *sw->byname,
						  cmp_named);
		at = hit ? hit->row : sw->nrun;
		if (at == sw->nrun)
			sw = NULL;
		else if (sw->seen[at])
			return HCT_OK;  /* given twice */
		else
			sw->seen[at] = true;
	}
	if ((st = hct_lbm_summary_state(path, &state, sha)))
		return st;
	if (state != HCT_LBM_RUN_DONE)
		return note(c, "%s: %s", path, state == HCT_LBM_RUN_NONE ? "no summary (not run, or "
			    "not finished)" : "incomplete (the run was interrupted?)");
	struct run *rr = realloc(c->run, (c->nrun + 1) * sizeof *rr);
	if (!rr)
		return hct_error(HCT_ENOMEM, "no memory");
	c->run = rr;
	struct run *r = &rr[c->nrun];
	memset(r, 0, sizeof *r);
	if (!(r->path = dupstr(path)))
		return HCT_ENOMEM;
	memcpy(r->sha, sha, sizeof r->sha);
	r->sw = sw ? (long)(sw - c->sw) : -1;
	r->at = at;
	if ((st = hct_tabread_file(path, &r->t))) {
		free(r->path);
		return st;
	}
	c->nrun++;
	return read_comments(r);
}

static int add_arg(struct collect *c, const char *arg)
{
	char path[1100];
	struct stat sb;
	struct runs *sw;
	int st;
	if (stat(arg, &sb) != 0 || !S_ISDIR(sb.st_mode))
		return add_summary(c, arg);
	/* a sweep's directory: every run it lists */
	if ((st = join(path, sizeof path, arg, "sweep.tsv")))
		return st;
	if (stat(path, &sb) == 0) {
		char dir[1100];
		snprintf(dir, sizeof dir, "%s", arg);
		size_t n = strlen(dir);
		while (n > 1 && dir[n - 1] == '/')
			dir[--n] = '\0';
		if ((st = find_sweep(c, dir, &sw)))
			return st;
		for (size_t i = 0; sw && i < sw->nrun; i++) {
			char rd[1100];
			if ((st = join(rd, sizeof rd, dir, sw->cells[i * (1 + sw->nkey)])) ||
			    (st = join(path, sizeof path, rd, "summary.tsv")) ||
			    (st = add_summary(c, path)))
				return st;
		}
		return HCT_OK;
	}
	if ((st = join(path, sizeof path, arg, "summary.tsv")))
		return st;
	return add_summary(c, path);
}

static bool same_keys(const struct runs *a, const struct runs *b)
{
	if (!a || !b)
		return a == b;
	if (a->nkey != b->nkey)
		return false;
	for (size_t k = 0; k < a->nkey; k++)
		if (strcmp(a->keys[k], b->keys[k]) != 0)
			return false;
	return true;
}

static bool has_line(const struct run *r, const char *s)
{
	for (size_t k = 0; k < r->ncom; k++)
		if (strcmp(r->com[k], s) == 0)
			return true;
	return false;
}

static const struct runs *sweep_of(const struct collect *c, const struct run *r)
{
	return r->sw < 0 ? NULL : &c->sw[r->sw];
}

/* Run r's value of swept key k. */
static const char *value_of(const struct collect *c, const struct run *r, size_t k)
{
	const struct runs *sw = sweep_of(c, r);
	return sw->cells[r->at * (1 + sw->nkey) + 1 + k];
}

/* A swept key's column: its values as numbers, or (when one is not a
 * number) the index of each run's value among the distinct ones in the
 * order first met. */
struct keycol {
	char *name;             /* section_key */
	bool numeric;
	const char **dist;      /* the distinct values, when not numeric */
	size_t ndist;
	double *v;              /* one per run */
};

static int key_column(const struct collect *c, size_t k, struct keycol *kc)
{
	const struct runs *sw0 = sweep_of(c, &c->run[0]);
	if (!(kc->name = dupstr(sw0->keys[k])))
		return HCT_ENOMEM;
	for (char *p = kc->name; *p; p++)
		if (*p == '.')
			*p = '_';
	if (!(kc->v = calloc(c->nrun, sizeof *kc->v)) ||
	    !(kc->dist = calloc(c->nrun, sizeof *kc->dist)))
		return hct_error(HCT_ENOMEM, "no memory");
	kc->numeric = true;
	for (size_t i = 0; i < c->nrun && kc->numeric; i++)
		kc->numeric = hct_parse_double(value_of(c, &c->run[i], k), &kc->v[i]) == HCT_OK;
	hct_error_clear();
	if (kc->numeric)
		return HCT_OK;
	for (size_t i = 0; i < c->nrun; i++) {
		const char *s = value_of(c, &c->run[i], k);
		size_t d = 0;
		while (d < kc->ndist && strcmp(kc->dist[d], s) != 0)
			d++;
		if (d == kc->ndist)
			kc->dist[kc->ndist++] = s;
		kc->v[i] = (double)d;
	}
	return HCT_OK;
}

static int write_table(struct collect *c, FILE *out, const char *tool)
{
	const struct run *r0 = &c->run[0];
	const struct runs *sw0 = sweep_of(c, r0);
	const size_t nk = sw0 ? sw0->nkey : 0, ns = r0->t.ncol;
	const size_t ncol = ns + nk;
	struct hct_table t;
	int st = HCT_OK;
	const char **cols = calloc(ncol, sizeof *cols);
	struct keycol *kc = calloc(nk + 1, sizeof *kc);
	double *v = calloc(ncol, sizeof *v);
	if (!cols || !kc || !v) {
		st = hct_error(HCT_ENOMEM, "no memory");
		goto out;
	}
	for (size_t j = 0; j < ns; j++)
		cols[j] = r0->t.cols[j];
	for (size_t k = 0; k < nk; k++) {
		if ((st = key_column(c, k, &kc[k])))
			goto out;
		cols[ns + k] = kc[k].name;
	}
	hct_table_init(&t, out);
	hct_table_comment(&t, "%s %s: %zu runs collected, one row each (--collect)", tool,
			  HCT_VERSION, c->nrun);
	hct_table_comment(&t, "the comment lines every run's summary has:");
	for (size_t k = 0; k < r0->ncom; k++) {
		bool common = strncmp(r0->com[k], "# scene: sha256 = ", 18) != 0;
		for (size_t i = 1; i < c->nrun && common; i++)
			common = has_line(&c->run[i], r0->com[k]);
		if (common)
			hct_table_comment(&t, "%s", r0->com[k][1] == ' ' ? r0->com[k] + 2
								       : r0->com[k] + 1);
	}
	if (nk && sw0->line)
		hct_table_comment(&t, "%s", sw0->line + 2);
	for (size_t i = 0; i < c->nrun; i++)
		hct_table_comment(&t, "run %zu: %s scene sha256 = %s", i, c->run[i].path,
				  c->run[i].sha);
	for (size_t k = 0; k < nk; k++) {
		if (kc[k].numeric)
			continue;
		char buf[900];
		size_t len = 0;
		for (size_t d = 0; d < kc[k].ndist; d++) {
			int n = snprintf(buf + len, sizeof buf - len, "%s%zu = %s", d ? ", " : "", d,
					 kc[k].dist[d]);
			if (n < 0 || (size_t)n >= sizeof buf - len) {
				snprintf(buf + len, sizeof buf - len, " ...");
				break;
			}
			len += (size_t)n;
		}
		hct_table_comment(&t, "%s: the index of the value, %s", kc[k].name, buf);
	}
	hct_table_columns(&t, ncol, cols);
	for (size_t i = 0; i < c->nrun && !st; i++) {
		for (size_t j = 0; j < ns; j++)
			v[j] = hct_tabread_at(&c->run[i].t, 0, j);
		for (size_t k = 0; k < nk; k++)
			v[ns + k] = kc[k].v[i];
		st = hct_table_row(&t, v);
	}
	if (!st)
		st = hct_table_finish(&t);
out:
	free(cols);
	for (size_t k = 0; kc && k < nk; k++) {
		free(kc[k].name);
		free(kc[k].dist);
		free(kc[k].v);
	}
	free(kc);
	free(v);
	return st;
}

int hct_lbm_collect(const char *const *args, size_t nargs, FILE *out, const char *tool,
		    struct hct_lbm_collect_notes *notes)
{
	struct collect c = {NULL, 0, NULL, 0, notes};
	int st = HCT_OK;
	notes->missing = NULL;
	notes->nmissing = 0;
	for (size_t i = 0; i < nargs && !st; i++)
		st = add_arg(&c, args[i]);
	/* the runs of the sweeps met that were not given or not finished */
	for (size_t k = 0; k < c.nsw && !st; k++)
		for (size_t i = 0; i < c.sw[k].nrun && !st; i++)
			if (!c.sw[k].seen[i])
				st = note(&c, "%s/%s: not among the runs given", c.sw[k].dir,
					  c.sw[k].cells[i * (1 + c.sw[k].nkey)]);
	if (!st && c.nrun == 0)
		st = hct_error(HCT_EINVAL, "no finished run among the %zu given (%zu missing or "
			       "unfinished)", nargs, notes->nmissing);
	for (size_t i = 1; i < c.nrun && !st; i++) {
		const struct run *a = &c.run[0], *b = &c.run[i];
		bool same = a->t.ncol == b->t.ncol;
		for (size_t j = 0; same && j < a->t.ncol; j++)
			same = strcmp(a->t.cols[j], b->t.cols[j]) == 0;
		if (!same)
			st = hct_error(HCT_ESYNTAX, "%s: its columns differ from those of %s: "
				       "summaries of different kinds of runs (with and without "
				       "cells?) do not join", b->path, a->path);
		else if (!same_keys(sweep_of(&c, a), sweep_of(&c, b)))
			st = hct_error(HCT_ESYNTAX, "%s: its swept keys (%s) differ from those of "
				       "%s (%s)", b->path, b->sw >= 0 ? "its sweep.tsv" : "no sweep.tsv",
				       a->path, a->sw >= 0 ? "its sweep.tsv" : "no sweep.tsv");
	}
	for (size_t i = 0; i < c.nrun && !st; i++)
		if (c.run[i].t.nrow != 1)
			st = hct_error(HCT_ESYNTAX, "%s: %zu rows: a run's summary has one",
				       c.run[i].path, c.run[i].t.nrow);
	if (!st)
		st = write_table(&c, out, tool);
	for (size_t i = 0; i < c.nrun; i++) {
		free(c.run[i].path);
		hct_tabread_free(&c.run[i].t);
		free_strs(c.run[i].com, c.run[i].ncom);
	}
	free(c.run);
	for (size_t k = 0; k < c.nsw; k++)
		runs_free(&c.sw[k]);
	free(c.sw);
	return st;
}
