/* checkpoint.c — versioned, checksummed, atomically written checkpoints
 * of the lattice (format in checkpoint.h). */
#include "lbm/checkpoint.h"
#include "core/status.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAGIC "HCTLBMCK"
#define ORDER_MARK 0x01020304u
enum { NHEAD_I = 4, NHEAD_D = 7, HEAD_BYTES = 40 + 8 * (NHEAD_I + NHEAD_D) };
/* Version 3: the text's length at HEAD_BYTES, the text from TEXT_AT. */
enum { TEXT_AT = HEAD_BYTES + 8 };

/* The header of a text of T bytes, padded to whole 8-byte words. */
static uint64_t text_header(uint64_t T)
{
	return TEXT_AT + (T + 7) / 8 * 8;
}

static uint64_t mix(uint64_t h, const unsigned char *p, size_t n)
{
	size_t k = 0;
	for (; k + 8 <= n; k += 8) {
		uint64_t w;
		memcpy(&w, p + k, 8);
		h = (h ^ w) * 0x100000001b3ull;
		h ^= h >> 29;
	}
	for (; k < n; k++)
		h = (h ^ p[k]) * 0x100000001b3ull;
	return h;
}

static uint64_t finish(uint64_t h)
{
	h ^= h >> 33;
	h *= 0xff51afd7ed558ccdull;
	h ^= h >> 33;
	h *= 0xc4ceb9fe1a85ec53ull;
	h ^= h >> 33;
	return h;
}

/* The file's checksum of the n bytes at p (the bytes from offset 40 on,
 * in one piece: every part the writer mixes is a multiple of 8 bytes). */
uint64_t hct_lbm_ckpt_checksum(const void *p, size_t n)
{
	return finish(mix(0xcbf29ce484222325ull, p, n));
}

static void put64(unsigned char *b, uint64_t v)
{
	memcpy(b, &v, 8);
}

static uint64_t get64(const unsigned char *b)
{
	uint64_t v;
	memcpy(&v, b, 8);
	return v;
}

static void putd(unsigned char *b, double v)
{
	memcpy(b, &v, 8);
}

static double getd(const unsigned char *b)
{
	double v;
	memcpy(&v, b, 8);
	return v;
}

/* The first HEAD_BYTES of a header of hb bytes (the rest zeroed). */
static void make_header(unsigned char *h, uint64_t hb, const struct hct_lbm *lb,
			const struct hct_lbm_ckpt_meta *m, uint64_t payload, uint32_t v)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	uint32_t order = ORDER_MARK;
	memset(h, 0, hb);
	memcpy(h, MAGIC, 8);
	memcpy(h + 8, &v, 4);
	memcpy(h + 12, &order, 4);
	put64(h + 16, hb);
	put64(h + 24, payload);
	unsigned char *q = h + 40;
	int64_t iv[NHEAD_I] = {p->nx, p->ny, hct_lbm_time(lb), (int64_t)p->collision};
	double dv[NHEAD_D] = {p->tau, p->magic, p->gx, p->gy, m->dmass0, m->flux_prev,
			      (double)m->sample_prev};
	for (int k = 0; k < NHEAD_I; k++, q += 8)
		memcpy(q, &iv[k], 8);
	for (int k = 0; k < NHEAD_D; k++, q += 8)
		putd(q, dv[k]);
}

static int write_all(int fd, const void *buf, size_t n, const char *path)
{
	const unsigned char *p = buf;
	while (n > 0) {
		ssize_t w = write(fd, p, n > (1u << 30) ? (1u << 30) : n);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			return hct_error(HCT_EIO, "%s: write error: %s", path, strerror(errno));
		}
		p += w;
		n -= (size_t)w;
	}
	return HCT_OK;
}

/* The directory of path, so that the rename itself reaches the disk. */
static void sync_dir(const char *path)
{
	char dir[4096];
	const char *slash = strrchr(path, '/');
	if (!slash)
		strcpy(dir, ".");
	else if (slash == path)
		strcpy(dir, "/");
	else {
		size_t n = (size_t)(slash - path);
		if (n >= sizeof dir)
			return;
		memcpy(dir, path, n);
		dir[n] = '\0';
	}
	int fd = open(dir, O_RDONLY);
	if (fd >= 0) {
		fsync(fd);
		close(fd);
	}
}

/* Contract: HCT_OK, or HCT_EIO with the reason; PATH is either the old
 * file or the complete new one, never a partial file. */
int hct_lbm_ckpt_write(const char *path, struct hct_lbm *lb, const struct hct_lbm_ckpt_meta *m)
{
	return hct_lbm_ckpt_write_ext(path, lb, m, NULL, 0, NULL);
}

int hct_lbm_ckpt_write_ext(const char *path, struct hct_lbm *lb,
			   const struct hct_lbm_ckpt_meta *m, const double *ext, size_t next,
			   const char *scene)
{
	const double *state = hct_lbm_state(lb);
	uint64_t payload = hct_lbm_state_size(lb) * sizeof(double);
	uint64_t extbytes = (uint64_t)next * sizeof(double);
	const uint64_t T = scene ? strlen(scene) : 0, hb = scene ? text_header(T) : HEAD_BYTES;
	char tmp[4200];
	int st, fd;
	if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid()) >= (int)sizeof tmp)
		return hct_error(HCT_EIO, "%s: path too long", path);
	unsigned char *head = malloc(hb);
	if (!head)
		return hct_error(HCT_ENOMEM, "%s: no memory for the checkpoint's header", path);
	make_header(head, hb, lb, m, payload + extbytes,
		    scene  ? HCT_LBM_CKPT_VERSION_SCENE
		    : next ? HCT_LBM_CKPT_VERSION_EXT
			   : HCT_LBM_CKPT_VERSION);
	if (scene) {
		put64(head + HEAD_BYTES, T);
		memcpy(head + TEXT_AT, scene, T);
	}
	/* Every part is whole 8-byte words: mixing them one after the other
	 * is mixing the file from byte 40 on. */
	uint64_t h = mix(0xcbf29ce484222325ull, head + 40, hb - 40);
	h = mix(h, (const unsigned char *)state, payload);
	if (next)
		h = mix(h, (const unsigned char *)ext, extbytes);
	h = finish(h);
	put64(head + 32, h);
	if ((fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644)) < 0) {
		free(head);
		return hct_error(HCT_EIO, "%s: cannot create: %s", tmp, strerror(errno));
	}
	st = write_all(fd, head, hb, tmp);
	free(head);
	if (!st)
		st = write_all(fd, state, payload, tmp);
	if (!st && next)
		st = write_all(fd, ext, extbytes, tmp);
	if (!st && fsync(fd) != 0)
		st = hct_error(HCT_EIO, "%s: fsync: %s", tmp, strerror(errno));
	if (close(fd) != 0 && !st)
		st = hct_error(HCT_EIO, "%s: close: %s", tmp, strerror(errno));
	if (!st && rename(tmp, path) != 0)
		st = hct_error(HCT_EIO, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
	if (st) {
		unlink(tmp);
		return st;
	}
	sync_dir(path);
	return HCT_OK;
}

/* A stored double for a message: never "nan" or "inf". */
static const char *show(double x)
{
	static _Thread_local char buf[4][32];
	static _Thread_local int k;
	char *b = buf[k++ % 4];
	if (isnan(x))
		return "not a number";
	if (isinf(x))
		return x > 0 ? "+infinity" : "-infinity";
	snprintf(b, sizeof buf[0], "%.17g", x);
	return b;
}

static int read_all(FILE *f, void *buf, size_t n)
{
	return fread(buf, 1, n, f) == n ? 0 : -1;
}

int hct_lbm_ckpt_read(const char *path, struct hct_lbm *lb, struct hct_lbm_ckpt_meta *m)
{
	double *ext;
	size_t n;
	char *scene;
	int st = hct_lbm_ckpt_read_ext(path, lb, m, &ext, &n, &scene);
	free(ext);
	free(scene);
	return st;
}

/* Version 3's text in the header of hb bytes: NULL and HCT_OK for an
 * older version, else a malloc'ed copy in *text, or HCT_EIO. */
static int header_text(const char *path, const unsigned char *head, uint64_t hb,
		       uint32_t version, char **text)
{
	*text = NULL;
	if (version != HCT_LBM_CKPT_VERSION_SCENE)
		return HCT_OK;
	const uint64_t T = get64(head + HEAD_BYTES);
	if (T > hb - TEXT_AT || text_header(T) != hb)
		return hct_error(HCT_EIO, "%s: a scene text of %llu bytes in a header of %llu: "
				 "damaged", path, (unsigned long long)T, (unsigned long long)hb);
	const unsigned char *t = head + TEXT_AT;
	if (memchr(t, '\0', T))
		return hct_error(HCT_EIO, "%s: the scene text holds a NUL byte: damaged", path);
	for (uint64_t k = TEXT_AT + T; k < hb; k++)
		if (head[k])
			return hct_error(HCT_EIO, "%s: the scene text's padding is not zero: "
					 "damaged", path);
	if (!(*text = malloc(T + 1)))
		return hct_error(HCT_ENOMEM, "%s: no memory for the scene text", path);
	memcpy(*text, t, T);
	(*text)[T] = '\0';
	return HCT_OK;
}

int hct_lbm_ckpt_read_ext(const char *path, struct hct_lbm *lb, struct hct_lbm_ckpt_meta *m,
			  double **ext, size_t *next, char **scene)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	unsigned char first[40], *head = NULL;
	uint32_t version, order;
	uint64_t payload = hct_lbm_state_size(lb) * sizeof(double);
	struct stat sb;
	*ext = NULL;
	*next = 0;
	*scene = NULL;
	FILE *f = fopen(path, "rb");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	if (fstat(fileno(f), &sb) != 0 || read_all(f, first, 40) != 0) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: not a checkpoint (shorter than its header)", path);
	}
	if (memcmp(first, MAGIC, 8) != 0) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: not an hct-lbm checkpoint (bad magic)", path);
	}
	memcpy(&version, first + 8, 4);
	memcpy(&order, first + 12, 4);
	if (order != ORDER_MARK) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: written on a machine of the other byte order", path);
	}
	if (version != HCT_LBM_CKPT_VERSION && version != HCT_LBM_CKPT_VERSION_EXT &&
	    version != HCT_LBM_CKPT_VERSION_SCENE) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: checkpoint version %u, this program reads versions "
				 "%d to %d", path, (unsigned)version, HCT_LBM_CKPT_VERSION,
				 HCT_LBM_CKPT_VERSION_SCENE);
	}
	uint64_t hb = get64(first + 16), pb = get64(first + 24), sum = get64(first + 32);
	const bool v3 = version == HCT_LBM_CKPT_VERSION_SCENE;
	if (v3 ? hb < TEXT_AT || hb % 8 != 0 || hb > (uint64_t)sb.st_size : hb != HEAD_BYTES) {
		fclose(f);
		if (v3)
			return hct_error(HCT_EIO, "%s: header of %llu bytes: damaged (a version-3 "
					 "header has at least %d, a multiple of 8)", path,
					 (unsigned long long)hb, TEXT_AT);
		return hct_error(HCT_EIO, "%s: header of %llu bytes, expected %d", path,
				 (unsigned long long)hb, HEAD_BYTES);
	}
	if ((uint64_t)sb.st_size != hb + pb) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: %lld bytes, the header announces %llu + %llu: "
				 "truncated or damaged", path, (long long)sb.st_size,
				 (unsigned long long)hb, (unsigned long long)pb);
	}
	if (!(head = malloc(hb))) {
		fclose(f);
		return hct_error(HCT_ENOMEM, "%s: no memory for the checkpoint's header", path);
	}
	memcpy(head, first, 40);
	int st;
	if (read_all(f, head + 40, hb - 40) != 0) {
		free(head);
		fclose(f);
		return hct_error(HCT_EIO, "%s: read error in the header", path);
	}
	if ((st = header_text(path, head, hb, version, scene))) {
		free(head);
		fclose(f);
		return st;
	}
	int64_t iv[NHEAD_I];
	double dv[NHEAD_D];
	for (int k = 0; k < NHEAD_I; k++)
		memcpy(&iv[k], head + 40 + 8 * k, 8);
	for (int k = 0; k < NHEAD_D; k++)
		dv[k] = getd(head + 40 + 8 * (NHEAD_I + k));
	/* Version 2 has an extension, version 3 may have one. */
	const bool has_ext = version == HCT_LBM_CKPT_VERSION_EXT || (v3 && pb > payload);
	double *buf = NULL, *eb = NULL;
	if (iv[0] != p->nx || iv[1] != p->ny || (!has_ext && pb != payload) ||
	    (has_ext && (pb <= payload || (pb - payload) % 8 != 0))) {
		st = hct_error(HCT_EINVAL, "%s: lattice %lld x %lld, the scene has %ld x %ld", path,
			       (long long)iv[0], (long long)iv[1], p->nx, p->ny);
		goto fail;
	}
	const uint64_t extbytes = pb - payload;
	buf = malloc(payload);
	eb = has_ext ? malloc(extbytes) : NULL;
	if (!buf || (has_ext && !eb)) {
		st = hct_error(HCT_ENOMEM, "%s: no memory to read the checkpoint", path);
		goto fail;
	}
	if (read_all(f, buf, payload) != 0 || (has_ext && read_all(f, eb, extbytes) != 0)) {
		st = hct_error(HCT_EIO, "%s: read error in the populations", path);
		goto fail;
	}
	uint64_t h = mix(0xcbf29ce484222325ull, head + 40, hb - 40);
	h = mix(h, (const unsigned char *)buf, payload);
	if (has_ext)
		h = mix(h, (const unsigned char *)eb, extbytes);
	h = finish(h);
	if (h != sum) {
		st = hct_error(HCT_EIO, "%s: checksum mismatch: the file is corrupted", path);
		goto fail;
	}
	/* Continuing exactly needs exactly the same physics. */
	const char *what = NULL;
	if (iv[3] != (int64_t)p->collision)
		what = "collision";
	else if (dv[0] != p->tau)
		what = "tau";
	else if (p->collision == HCT_LBM_TRT && dv[1] != p->magic)
		what = "magic";
	else if (dv[2] != p->gx || dv[3] != p->gy)
		what = "body force";
	if (what) {
		st = hct_error(HCT_EINVAL, "%s: written with another %s than the scene's "
			       "(tau %s, magic %s, g %s)", path, what, show(dv[0]), show(dv[1]),
			       show(dv[2]));
		goto fail;
	}
	if (iv[2] < 0) {
		st = hct_error(HCT_EIO, "%s: negative step count", path);
		goto fail;
	}
	/* The bookkeeping the run's guards and stop test rely on: a reference
	 * mass M_0 = nodes + dmass0 that is finite and positive, a finite
	 * last flux, and a last sample step -1 or in 0..step. */
	const double nodes = (double)p->nx * (double)p->ny;
	if (!isfinite(dv[4]) || !(nodes + dv[4] > 0.0) || !isfinite(dv[5]) ||
	    !(dv[6] >= -1.0 && dv[6] <= (double)iv[2] && dv[6] == floor(dv[6]))) {
		st = hct_error(HCT_EIO, "%s: damaged run bookkeeping: reference mass M_0 - nodes "
			       "= %s, last sampled flux = %s, last sample step = %s (want M_0 > 0, "
			       "a finite flux and a step in -1..%lld)", path, show(dv[4]),
			       show(dv[5]), show(dv[6]), (long long)iv[2]);
		goto fail;
	}
	fclose(f);
	free(head);
	memcpy(hct_lbm_state(lb), buf, payload);
	free(buf);
	hct_lbm_set_time(lb, (long)iv[2]);
	m->dmass0 = dv[4];
	m->flux_prev = dv[5];
	m->sample_prev = (long)dv[6];
	*ext = eb;
	*next = has_ext ? (size_t)(extbytes / 8) : 0;
	return HCT_OK;
fail:
	fclose(f);
	free(head);
	free(buf);
	free(eb);
	free(*scene);
	*scene = NULL;
	return st;
}
