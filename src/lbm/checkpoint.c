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

static void make_header(unsigned char *h, const struct hct_lbm *lb,
			const struct hct_lbm_ckpt_meta *m, uint64_t payload, uint32_t v)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	uint32_t order = ORDER_MARK;
	memset(h, 0, HEAD_BYTES);
	memcpy(h, MAGIC, 8);
	memcpy(h + 8, &v, 4);
	memcpy(h + 12, &order, 4);
	put64(h + 16, HEAD_BYTES);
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
	return hct_lbm_ckpt_write_ext(path, lb, m, NULL, 0);
}

int hct_lbm_ckpt_write_ext(const char *path, struct hct_lbm *lb,
			   const struct hct_lbm_ckpt_meta *m, const double *ext, size_t next)
{
	unsigned char head[HEAD_BYTES];
	const double *state = hct_lbm_state(lb);
	uint64_t payload = hct_lbm_state_size(lb) * sizeof(double);
	uint64_t extbytes = (uint64_t)next * sizeof(double);
	char tmp[4200];
	int st, fd;
	if (snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid()) >= (int)sizeof tmp)
		return hct_error(HCT_EIO, "%s: path too long", path);
	make_header(head, lb, m, payload + extbytes,
		    next ? HCT_LBM_CKPT_VERSION_EXT : HCT_LBM_CKPT_VERSION);
	/* Both parts are whole 8-byte words: mixing them one after the other
	 * is mixing the payload. */
	uint64_t h = mix(0xcbf29ce484222325ull, head + 40, HEAD_BYTES - 40);
	h = mix(h, (const unsigned char *)state, payload);
	if (next)
		h = mix(h, (const unsigned char *)ext, extbytes);
	h = finish(h);
	put64(head + 32, h);
	if ((fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644)) < 0)
		return hct_error(HCT_EIO, "%s: cannot create: %s", tmp, strerror(errno));
	st = write_all(fd, head, HEAD_BYTES, tmp);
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
	int st = hct_lbm_ckpt_read_ext(path, lb, m, &ext, &n);
	free(ext);
	return st;
}

int hct_lbm_ckpt_read_ext(const char *path, struct hct_lbm *lb, struct hct_lbm_ckpt_meta *m,
			  double **ext, size_t *next)
{
	const struct hct_lbm_params *p = hct_lbm_get_params(lb);
	unsigned char head[HEAD_BYTES];
	uint32_t version, order;
	uint64_t payload = hct_lbm_state_size(lb) * sizeof(double);
	struct stat sb;
	*ext = NULL;
	*next = 0;
	FILE *f = fopen(path, "rb");
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	if (fstat(fileno(f), &sb) != 0 || read_all(f, head, 40) != 0) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: not a checkpoint (shorter than its header)", path);
	}
	if (memcmp(head, MAGIC, 8) != 0) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: not an hct-lbm checkpoint (bad magic)", path);
	}
	memcpy(&version, head + 8, 4);
	memcpy(&order, head + 12, 4);
	if (order != ORDER_MARK) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: written on a machine of the other byte order", path);
	}
	if (version != HCT_LBM_CKPT_VERSION && version != HCT_LBM_CKPT_VERSION_EXT) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: checkpoint version %u, this program reads versions "
				 "%d and %d", path, (unsigned)version, HCT_LBM_CKPT_VERSION,
				 HCT_LBM_CKPT_VERSION_EXT);
	}
	uint64_t hb = get64(head + 16), pb = get64(head + 24), sum = get64(head + 32);
	if (hb != HEAD_BYTES) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: header of %llu bytes, expected %d", path,
				 (unsigned long long)hb, HEAD_BYTES);
	}
	if ((uint64_t)sb.st_size != hb + pb) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: %lld bytes, the header announces %llu + %llu: "
				 "truncated or damaged", path, (long long)sb.st_size,
				 (unsigned long long)hb, (unsigned long long)pb);
	}
	if (read_all(f, head + 40, HEAD_BYTES - 40) != 0) {
		fclose(f);
		return hct_error(HCT_EIO, "%s: read error in the header", path);
	}
	int64_t iv[NHEAD_I];
	double dv[NHEAD_D];
	for (int k = 0; k < NHEAD_I; k++)
		memcpy(&iv[k], head + 40 + 8 * k, 8);
	for (int k = 0; k < NHEAD_D; k++)
		dv[k] = getd(head + 40 + 8 * (NHEAD_I + k));
	const bool has_ext = version == HCT_LBM_CKPT_VERSION_EXT;
	if (iv[0] != p->nx || iv[1] != p->ny || (!has_ext && pb != payload) ||
	    (has_ext && (pb <= payload || (pb - payload) % 8 != 0))) {
		fclose(f);
		return hct_error(HCT_EINVAL, "%s: lattice %lld x %lld, the scene has %ld x %ld",
				 path, (long long)iv[0], (long long)iv[1], p->nx, p->ny);
	}
	const uint64_t extbytes = pb - payload;
	double *buf = malloc(payload), *eb = has_ext ? malloc(extbytes) : NULL;
	if (!buf || (has_ext && !eb)) {
		free(buf);
		free(eb);
		fclose(f);
		return hct_error(HCT_ENOMEM, "%s: no memory to read the checkpoint", path);
	}
	if (read_all(f, buf, payload) != 0 || (has_ext && read_all(f, eb, extbytes) != 0)) {
		free(buf);
		free(eb);
		fclose(f);
		return hct_error(HCT_EIO, "%s: read error in the populations", path);
	}
	fclose(f);
	uint64_t h = mix(0xcbf29ce484222325ull, head + 40, HEAD_BYTES - 40);
	h = mix(h, (const unsigned char *)buf, payload);
	if (has_ext)
		h = mix(h, (const unsigned char *)eb, extbytes);
	h = finish(h);
	if (h != sum) {
		free(buf);
		free(eb);
		return hct_error(HCT_EIO, "%s: checksum mismatch: the file is corrupted", path);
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
	if (what || iv[2] < 0) {
		free(buf);
		free(eb);
		if (!what)
			return hct_error(HCT_EIO, "%s: negative step count", path);
		return hct_error(HCT_EINVAL, "%s: written with another %s than the scene's "
				 "(tau %s, magic %s, g %s)", path, what, show(dv[0]), show(dv[1]),
				 show(dv[2]));
	}
	/* The bookkeeping the run's guards and stop test rely on: a reference
	 * mass M_0 = nodes + dmass0 that is finite and positive, a finite
	 * last flux, and a last sample step -1 or in 0..step. */
	const double nodes = (double)p->nx * (double)p->ny;
	if (!isfinite(dv[4]) || !(nodes + dv[4] > 0.0) || !isfinite(dv[5]) ||
	    !(dv[6] >= -1.0 && dv[6] <= (double)iv[2] && dv[6] == floor(dv[6]))) {
		free(buf);
		free(eb);
		return hct_error(HCT_EIO, "%s: damaged run bookkeeping: reference mass M_0 - nodes "
				 "= %s, last sampled flux = %s, last sample step = %s (want M_0 > 0, "
				 "a finite flux and a step in -1..%lld)", path, show(dv[4]),
				 show(dv[5]), show(dv[6]), (long long)iv[2]);
	}
	memcpy(hct_lbm_state(lb), buf, payload);
	free(buf);
	hct_lbm_set_time(lb, (long)iv[2]);
	m->dmass0 = dv[4];
	m->flux_prev = dv[5];
	m->sample_prev = (long)dv[6];
	*ext = eb;
	*next = has_ext ? (size_t)(extbytes / 8) : 0;
	return HCT_OK;
}
