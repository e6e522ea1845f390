/* scene_write.c — a parsed scene written back as a scene file, and the
 * scene's hash (scene.h).
 *
 * The text is the scene as the reader (lbm_conf.c) would take it back:
 * every section the scene has, every key with its value, in a fixed
 * order, so that two files that differ only in layout, comments, key
 * order, -s overrides or defaults left out render the same.  Values are
 * those the file asked for, not the derived ones: the drive as given
 * (g, umax, reynolds or shear), the step counts before a lowered drive
 * scaled them, ht or count or the positions, Ca or kappa, angles in
 * degrees.  A double is written as a whole number when it is one, else
 * in the fewest significant digits (up to 17) that read back to the same
 * bits, so the rendering of a rendering is the same text.
 */
#include "lbm/scene.h"
#include "core/sha256.h"
#include "core/status.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where the text goes: a file, or the digest. */
struct sink {
	FILE *f;
	struct hct_sha256 *h;
	char **text;
	size_t len, cap;
	bool failed;
};

static void put_text(struct sink *k, const char *buf, size_t len);

static void put(struct sink *k, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(struct sink *k, const char *fmt, ...)
{
	char buf[1200];
	va_list ap;
	va_start(ap, fmt);
	int n = vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (n < 0)
		return;
	size_t len = (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1;
	if (k->f)
		fwrite(buf, 1, len, k->f);
	if (k->h)
		hct_sha256_update(k->h, buf, len);
	put_text(k, buf, len);
}

/* Where the text goes: also a growing string (text, len, cap). */
static void put_text(struct sink *k, const char *buf, size_t len)
{
	if (!k->text || k->failed)
		return;
	if (k->len + len + 1 > k->cap) {
		size_t cap = 2 * (k->len + len + 1);
		char *t = realloc(*k->text, cap);
		if (!t) {
			k->failed = true;
			return;
		}
		*k->text = t;
		k->cap = cap;
	}
	memcpy(*k->text + k->len, buf, len);
	k->len += len;
	(*k->text)[k->len] = '\0';
}

/* x in the fewest %.Ng digits that strtod reads back exactly. */
static const char *num(char buf[32], double x)
{
	if (x == floor(x) && fabs(x) < 1e15) {
		snprintf(buf, 32, "%.0f", x);
		return buf;
	}
	for (int p = 1; p <= 17; p++) {
		snprintf(buf, 32, "%.*g", p, x);
		if (strtod(buf, NULL) == x)
			break;
	}
	return buf;
}

static void put_num(struct sink *k, const char *key, double x)
{
	char b[32];
	put(k, "%s = %s\n", key, num(b, x));
}

static void put_list(struct sink *k, const char *key, const double *v, long n)
{
	char b[32];
	put(k, "%s = ", key);
	for (long i = 0; i < n; i++)
		put(k, "%s%s", i ? "," : "", num(b, v[i]));
	put(k, "\n");
}

static void render(const struct hct_lbm_scene *sc, unsigned flags, struct sink *k)
{
	static const char *const drive[] = {"g", "umax", "reynolds", "shear"};
	const bool phys = flags & HCT_LBM_SCENE_PHYSICS;
	const struct hct_lbm_cells_opts *c = &sc->cells;
	const struct hct_lbm_run_opts *r = &sc->run;
	const bool low = sc->has_cells && c->lowered;

	put(k, "[lattice]\nW = %ld\nL = %ld\n", sc->lattice.ny, sc->lattice.nx);
	put_num(k, "tau", sc->lattice.tau);
	put(k, "collision = %s\n", sc->lattice.collision == HCT_LBM_BGK ? "bgk" : "trt");
	put_num(k, "magic", sc->lattice.magic);
	put(k, "\n[drive]\n");
	put_num(k, drive[sc->drive.kind], sc->drive.value);
	put(k, "\n[run]\nsteps = %ld\nwarmup = %ld\nsample = %ld\n",
	    low ? c->steps_asked : r->steps, low ? c->warmup_asked : r->warmup,
	    low ? c->sample_asked : r->sample);
	put_num(k, "tol", r->tol);
	put_num(k, "rel_err", r->rel_err);
	if (r->min_strain > 0.0)   /* only when given: the hashes of scenes before it stay */
		put_num(k, "min_strain", r->min_strain);
	if (!phys) {
		put(k, "check = %ld\n", r->check);
		put_num(k, "umax_stop", r->umax_stop);
		put_num(k, "mass_tol", r->mass_tol);
		put(k, "unsafe = %s\nthreads = %d\n", r->unsafe ? "yes" : "no", r->threads);
	}
	if (!phys && sc->has_output)
		put(k, "\n[output]\nvtk = %ld\nseries = %s\nprofile = %s\n", sc->output.vtk,
		    sc->output.series ? "yes" : "no", sc->output.profile ? "yes" : "no");
	if (!phys && sc->has_checkpoint) {
		put(k, "\n[checkpoint]\nevery = %ld\n", sc->checkpoint.every);
		put_num(k, "seconds", sc->checkpoint.seconds);
		put(k, "final = %s\nfile = %s\n", sc->checkpoint.final ? "yes" : "no",
		    sc->checkpoint.file);
	}
	if (!sc->has_cells)
		return;
	const struct hct_cells_params *p = &c->p;
	put(k, "\n[cells]\n");
	put_num(k, "R", p->R);
	put_num(k, "nu2d", p->nu2d);
	put(k, "nodes = %ld\n", p->nodes);
	if (c->nplaced > 0) {
		put_list(k, "x", c->x, c->nplaced);
		put_list(k, "y", c->y, c->nplaced);
		put_list(k, "angle", c->angle_deg, c->nplaced);
	} else {
		put(k, "seed = %lu\n", c->seed);
		if (c->ht_asked > 0.0)
			put_num(k, "ht", c->ht_asked);
		else
			put(k, "count = %ld\n", c->count);
	}
	put(k, "\n[membrane]\n");
	if (c->ca_given)
		put_num(k, "Ca", c->ca);
	else
		put_num(k, "kappa", p->membrane.kappa);
	if (p->membrane.ks == 0.0)
		put(k, "stretching = inextensible\n");
	else
		put_num(k, "stretching", p->membrane.ks);
	put_num(k, "area", p->membrane.ka);
	put(k, "kernel = %d\n", (int)p->kernel);
	put(k, "\n[interaction]\n");
	put_num(k, "range", p->range);
	put_num(k, "strength", p->strength);
}

/* Contract: sc as hct_lbm_scene_from_ini() made it.  HCT_EIO when the
 * stream reports an error (the caller closes it). */
int hct_lbm_scene_write(const struct hct_lbm_scene *sc, unsigned flags, FILE *f)
{
	struct sink k = {f, NULL, NULL, 0, 0, false};
	render(sc, flags, &k);
	if (fflush(f) != 0 || ferror(f))
		return hct_error(HCT_EIO, "write error in a scene file");
	return HCT_OK;
}

void hct_lbm_scene_sha256(const struct hct_lbm_scene *sc, char hex[65])
{
	struct hct_sha256 h;
	struct sink k = {NULL, &h, NULL, 0, 0, false};
	hct_sha256_init(&h);
	render(sc, HCT_LBM_SCENE_PHYSICS, &k);
	hct_sha256_hex(&h, hex);
}

/* Contract: see scene.h. */
size_t hct_lbm_scene_extensible(const char *line)
{
	static const char *const keys[] = {"steps = ", "rel_err = ", "min_strain = ", "tol = "};
	for (size_t k = 0; k < sizeof keys / sizeof *keys; k++)
		if (strncmp(line, keys[k], strlen(keys[k])) == 0)
			return strlen(keys[k]);
	return 0;
}

/* Contract: see scene.h. */
bool hct_lbm_scene_optional(const char *line)
{
	static const char key[] = "min_strain = ";
	return strncmp(line, key, sizeof key - 1) == 0;
}

/* The [run] lines hct_lbm_scene_extensible() names taken out of the
 * rendering t, in place. */
static void drop_extensible(char *t)
{
	char *w = t;
	bool in_run = false;
	for (const char *a = t; *a;) {
		const size_t la = strcspn(a, "\n") + (a[strcspn(a, "\n")] == '\n');
		if (*a == '[')
			in_run = strncmp(a, "[run]\n", 6) == 0;
		if (!(in_run && hct_lbm_scene_extensible(a))) {
			memmove(w, a, la);
			w += la;
		}
		a += la;
	}
	*w = '\0';
}

/* Contract: see scene.h. */
int hct_lbm_scene_text(const struct hct_lbm_scene *sc, unsigned flags, char **text)
{
	struct sink k = {NULL, NULL, text, 0, 0, false};
	*text = NULL;
	render(sc, flags & HCT_LBM_SCENE_CONTINUED ? HCT_LBM_SCENE_PHYSICS : flags, &k);
	if (k.failed || !*text) {
		free(*text);
		*text = NULL;
		return hct_error(HCT_ENOMEM, "no memory for the scene's text");
	}
	if (flags & HCT_LBM_SCENE_CONTINUED)
		drop_extensible(*text);
	return HCT_OK;
}

/* Contract: see scene.h. */
bool hct_lbm_scene_text_diff(const char *a, const char *b, char *what, size_t size)
{
	const char *sec = "";
	size_t ls = 0;
	while (*a || *b) {
		const size_t la = strcspn(a, "\n"), lb = strcspn(b, "\n");
		if (la != lb || strncmp(a, b, la) != 0) {
			snprintf(what, size, "%.*s%s'%.*s' against '%.*s'", (int)ls, sec,
				 ls ? " " : "", (int)la, a, (int)lb, b);
			return true;
		}
		if (*a == '[') {
			sec = a;
			ls = la;
		}
		a += la + (a[la] == '\n');
		b += lb + (b[lb] == '\n');
	}
	return false;
}
