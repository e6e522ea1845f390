/* series.c — warm-up (MSER), blocking (Flyvbjerg-Petersen, with
 * Jonsson's or the plateau rule), ratios and the stopping rule of
 * series.h, where the method is described. */
#include "core/series.h"
#include "core/mem.h"
#include "core/status.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct hct_series {
	double *x;      /* the samples */
	double *w;      /* workspace of the analysis, as long as x */
	size_t n, cap;
};

/* Fewest blocks of a level that enters the conservative error. */
#define CONSERVATIVE_MIN_BLOCKS 4

struct hct_series_opts hct_series_opts_default(void)
{
	return (struct hct_series_opts){
		.batch = 5,
		.detect_warmup = true,
		.min_blocks = 16,
		.plateau = HCT_SERIES_JONSSON,
		.alpha = 0.01,
		.extrapolate = true,
	};
}

/* HCT_OK, or HCT_EINVAL naming the first bad field. */
int hct_series_opts_check(const struct hct_series_opts *o)
{
	if (o->batch < 1)
		return hct_error(HCT_EINVAL, "series: batch = 0: the MSER batch must hold at least 1 sample");
	if (o->min_blocks < 2)
		return hct_error(HCT_EINVAL, "series: min_blocks = %zu: at least 2 blocks are needed "
				 "for an error", o->min_blocks);
	if (o->plateau != HCT_SERIES_JONSSON && o->plateau != HCT_SERIES_FP)
		return hct_error(HCT_EINVAL, "series: plateau rule %d is not one of JONSSON (%d), FP (%d)",
				 (int)o->plateau, HCT_SERIES_JONSSON, HCT_SERIES_FP);
	if (!isfinite(o->alpha))
		return hct_error(HCT_EINVAL, "series: alpha is %s: must be in (0, 0.5]",
				 hct_nonfinite_name(o->alpha));
	if (!(o->alpha > 0.0 && o->alpha <= 0.5))
		return hct_error(HCT_EINVAL, "series: alpha = %g: must be in (0, 0.5]", o->alpha);
	return HCT_OK;
}

/* Contract in series.h. */
int hct_series_alloc(struct hct_series **s, size_t capacity)
{
	*s = calloc(1, sizeof **s);
	if (!*s)
		return hct_error(HCT_ENOMEM, "out of memory for a series");
	int st;
	if ((st = hct_mem_alloc_array((void **)&(*s)->x, capacity, sizeof(double), "a series")) ||
	    (st = hct_mem_alloc_array((void **)&(*s)->w, capacity, sizeof(double), "a series"))) {
		hct_series_free(*s);
		*s = NULL;
		return st;
	}
	(*s)->cap = capacity;
	return HCT_OK;
}

void hct_series_free(struct hct_series *s)
{
	if (!s)
		return;
	free(s->x);
	free(s->w);
	free(s);
}

/* Room for need samples, doubling: a push costs O(1) amortised.  On
 * failure the capacity is unchanged (x may have grown; that is harmless). */
static int reserve(struct hct_series *s, size_t need)
{
	if (need <= s->cap)
		return HCT_OK;
	size_t cap = s->cap > 8 ? s->cap : 8;
	while (cap < need)
		cap = cap > SIZE_MAX / 2 ? need : 2 * cap;
	int st;
	if ((st = hct_mem_resize((void **)&s->x, cap, sizeof(double), "a series")) ||
	    (st = hct_mem_resize((void **)&s->w, cap, sizeof(double), "a series")))
		return st;
	s->cap = cap;
	return HCT_OK;
}

static int refuse(size_t i, double x)
{
	return hct_error(HCT_EINVAL, "series: sample %zu is %s: only finite values are kept", i,
			 hct_nonfinite_name(x));
}

/* Contract in series.h. */
int hct_series_push(struct hct_series *s, double x)
{
	if (!isfinite(x))
		return refuse(s->n, x);
	int st;
	if (s->n == s->cap && (st = reserve(s, s->n + 1)))
		return st;
	s->x[s->n++] = x;
	return HCT_OK;
}

/* Contract in series.h.  Room is made before x is read, so that a
 * length no memory can hold fails without touching x; the values are
 * checked before any is kept. */
int hct_series_append(struct hct_series *s, const double *x, size_t n)
{
	if (n > SIZE_MAX - s->n)
		return hct_error(HCT_ENOMEM, "out of memory for a series (%zu + %zu samples)", s->n, n);
	int st;
	if ((st = reserve(s, s->n + n)))
		return st;
	for (size_t i = 0; i < n; i++)
		if (!isfinite(x[i]))
			return refuse(s->n + i, x[i]);
	if (n)
		memcpy(s->x + s->n, x, n * sizeof *x);
	s->n += n;
	return HCT_OK;
}

void hct_series_clear(struct hct_series *s)
{
	s->n = 0;
}

size_t hct_series_len(const struct hct_series *s)
{
	return s->n;
}

const double *hct_series_data(const struct hct_series *s)
{
	return s->x;
}

/* Fewest samples the analysis accepts (saturating: options too large
 * for any series just make every series too short). */
static size_t min_len(const struct hct_series_opts *o)
{
	size_t a = o->min_blocks > SIZE_MAX / 2 ? SIZE_MAX : 2 * o->min_blocks;
	size_t b = o->batch > SIZE_MAX / 4 ? SIZE_MAX : 4 * o->batch;
	return a > b ? a : b;
}

/* MSER over the n samples x with batches of b: *d the warm-up in
 * batches; true when the minimum sits at the end of the search range
 * (m/2), i.e. the series is not yet stationary.  Batch means are added
 * from the end (Welford's update), so that the statistic of every
 * truncation comes in one pass without cancellation; they are taken
 * about the first sample, whose offset then costs no digits. */
static bool mser(const double *x, size_t n, size_t b, size_t *d)
{
	const size_t m = n / b, dmax = m / 2;
	double mean = 0.0, m2 = 0.0, best = HUGE_VAL;
	size_t cnt = 0, dbest = 0;
	for (size_t j = m; j-- > 0;) {
		double y = 0.0;
		for (size_t i = 0; i < b; i++)
			y += x[j * b + i] - x[0];
		y /= (double)b;
		cnt++;
		double delta = y - mean;
		mean += delta / (double)cnt;
		m2 += delta * (y - mean);
		if (j <= dmax) {
			double v = m2 / ((double)cnt * (double)cnt);
			if (v <= best) {
				best = v;
				dbest = j;
			}
		}
	}
	*d = dbest;
	return dmax > 0 && dbest == dmax;
}

/* Contract in series.h. */
int hct_series_warmup(const struct hct_series *s, const struct hct_series_opts *o,
		      size_t *warmup)
{
	int st;
	*warmup = 0;
	if ((st = hct_series_opts_check(o)))
		return st;
	if (s->n < min_len(o))
		return hct_error(HCT_ENOCONV, "the series is too short: %zu samples, at least %zu "
				 "needed", s->n, min_len(o));
	size_t d;
	if (mser(s->x, s->n, o->batch, &d)) {
		*warmup = s->n / 2;
		return hct_error(HCT_ENOCONV, "the series is not yet stationary: its MSER-%zu "
				 "statistic still falls at half the series (%zu samples)", o->batch,
				 s->n);
	}
	*warmup = d * o->batch;
	return HCT_OK;
}

/* The blocking levels of w[0..n-1] (n >= 2), which are overwritten. */
static int block(double *w, size_t n, struct hct_series_level *lv, size_t *nlv)
{
	size_t k = 0, size = 1;
	while (n >= 2 && k < HCT_SERIES_MAXLEVEL) {
		double sum = 0.0;
		for (size_t i = 0; i < n; i++)
			sum += w[i] - w[0];
		const double mean = w[0] + sum / (double)n;
		double c = 0.0, g = 0.0;
		for (size_t i = 0; i < n; i++) {
			double a = w[i] - mean;
			c += a * a;
			if (i + 1 < n)
				g += a * (w[i + 1] - mean);
		}
		c /= (double)n;
		g /= (double)n;
		if (!isfinite(c) || !isfinite(g))
			return hct_error(HCT_EDOMAIN, "the spread of the samples overflows a double "
					 "(blocks of %zu)", size);
		lv[k].block_size = size;
		lv[k].blocks = n;
		lv[k].err = sqrt(c / (double)(n - 1));
		lv[k].err_err = lv[k].err / sqrt(2.0 * (double)(n - 1));
		lv[k].rho1 = c > 0.0 ? g / c : 0.0;
		k++;
		for (size_t i = 0; i < n / 2; i++)
			w[i] = 0.5 * w[2 * i] + 0.5 * w[2 * i + 1]; /* no overflow */
		n /= 2;
		size *= 2;
	}
	*nlv = k;
	return HCT_OK;
}

/* Contract in series.h. */
int hct_series_levels(struct hct_series *s, size_t first, struct hct_series_level *lv,
		      size_t *nlv)
{
	*nlv = 0;
	if (first > s->n || s->n - first < 2)
		return hct_error(HCT_EINVAL, "blocking needs at least 2 samples, the series has %zu "
				 "after the first %zu", first < s->n ? s->n - first : 0, first);
	memcpy(s->w, s->x + first, (s->n - first) * sizeof *s->w);
	return block(s->w, s->n - first, lv, nlv);
}

/* The plateau level by Jonsson's test; false if no level passes. */
static bool jonsson(const struct hct_series_level *lv, size_t nlv, double alpha, size_t *j)
{
	double M[HCT_SERIES_MAXLEVEL], sum = 0.0;
	for (size_t k = nlv; k-- > 0;) {
		double nk = (double)lv[k].blocks;
		double t = lv[k].err > 0.0 ? lv[k].rho1 + (nk - 1.0) / (nk * nk) : 0.0;
		sum += nk * t * t;
		M[k] = sum;
	}
	for (size_t k = 0; k < nlv; k++)
		if (M[k] < gsl_cdf_chisq_Pinv(1.0 - alpha, (double)(nlv - k))) {
			*j = k;
			return true;
		}
	*j = nlv - 1;
	return false;
}

/* The plateau level by the Flyvbjerg-Petersen rule; false if none. */
static bool fp(const struct hct_series_level *lv, size_t nlv, size_t *j)
{
	for (size_t k = 0; k + 1 < nlv; k++)
		if (fabs(lv[k + 1].err - lv[k].err) <= lv[k].err_err) {
			*j = k;
			return true;
		}
	*j = nlv - 1;
	return false;
}

/* err, err_err, blocks, block_size, tau_int of r from the levels; the
 * error is the conservative one when `conservative` or when the plateau
 * rests on too few blocks. */
static void choose(const struct hct_series_level *lv, size_t nlv,
		   const struct hct_series_opts *o, bool conservative, struct hct_series_result *r)
{
	size_t j;
	bool found = o->plateau == HCT_SERIES_FP ? fp(lv, nlv, &j) : jonsson(lv, nlv, o->alpha, &j);
	double err = lv[j].err, err_err = lv[j].err_err;
	if (o->extrapolate) {
		if (j + 1 < nlv) {
			/* err^2 = 2 err_{j+1}^2 - err_j^2, its uncertainty from
			 * those of the two levels as if independent (they are
			 * positively correlated, so this overstates it); never
			 * below the larger blocks' estimate. */
			const double a = lv[j].err * lv[j].err, b = lv[j + 1].err * lv[j + 1].err;
			const double e = sqrt(fmax(2.0 * b - a, 0.0));
			j++;
			err = lv[j].err;
			err_err = lv[j].err_err;
			if (e > err) {
				double va = 2.0 * a * a / (double)(lv[j - 1].blocks - 1);
				double vb = 2.0 * b * b / (double)(lv[j].blocks - 1);
				err_err = sqrt(4.0 * vb + va) / (2.0 * e);
				err = e;
			}
		} else {
			found = false;
		}
	}
	if (!found || lv[j].blocks < o->min_blocks) {
		r->flags |= HCT_SERIES_FEWBLOCKS;
		conservative = true;
	}
	r->err = err;
	r->err_err = err_err;
	r->blocks = lv[j].blocks;
	r->block_size = lv[j].block_size;
	if (conservative) {
		double big = err + err_err;
		for (size_t k = 0; k < nlv; k++)
			if (lv[k].blocks >= CONSERVATIVE_MIN_BLOCKS && lv[k].err + lv[k].err_err > big) {
				big = lv[k].err + lv[k].err_err;
				r->err_err = lv[k].err_err;
				r->blocks = lv[k].blocks;
				r->block_size = lv[k].block_size;
			}
		r->err = big;
	}
	r->tau_int = lv[0].err > 0.0 ? 0.5 * (r->err / lv[0].err) * (r->err / lv[0].err) : 0.5;
}

/* The mean, summed about the first sample: exact for a constant series,
 * and the offset of an observable does not cost digits. */
static int mean_of(const double *x, size_t n, double *mean)
{
	double sum = 0.0;
	for (size_t i = 0; i < n; i++)
		sum += x[i] - x[0];
	*mean = x[0] + sum / (double)n;
	if (!isfinite(sum) || !isfinite(*mean))
		return hct_error(HCT_EDOMAIN, "the sum of the samples overflows a double");
	return HCT_OK;
}

/* The warm-up of s (the fallback with its flag when *status is
 * HCT_ENOCONV), its message kept. */
static size_t warmup_of(const struct hct_series *s, const struct hct_series_opts *o,
			unsigned *flags, int *status)
{
	size_t d = 0;
	if (s->n < min_len(o)) {
		*flags |= HCT_SERIES_SHORT;
		*status = hct_series_warmup(s, o, &d);
		return 0;
	}
	if (!o->detect_warmup)
		return 0;
	int st = hct_series_warmup(s, o, &d);
	if (st) {
		*flags |= HCT_SERIES_TRANSIENT;
		*status = st;
	}
	return d;
}

/* r from the samples x[d..n-1] of the analysis (w the workspace). */
static int finish(const double *x, double *w, size_t n, size_t d, double mean,
		  const struct hct_series_opts *o, struct hct_series_result *r)
{
	r->n = n;
	r->warmup = d;
	r->used = n - d;
	r->mean = mean;
	if (r->used < 2) {
		r->err = fabs(mean);
		r->err_err = 0.0;
		r->tau_int = 0.5;
		r->blocks = r->used;
		r->block_size = 1;
		return HCT_OK;
	}
	struct hct_series_level lv[HCT_SERIES_MAXLEVEL];
	size_t nlv;
	if (x != w)
		memcpy(w, x + d, r->used * sizeof *w);
	int st = block(w, r->used, lv, &nlv);
	if (st)
		return st;
	choose(lv, nlv, o, r->flags != 0, r);
	return HCT_OK;
}

/* max - min of x[0..n-1] (0 for n = 0); HCT_EDOMAIN if it overflows. */
static int spread_of(const double *x, size_t n, double *spread)
{
	double lo = n ? x[0] : 0.0, hi = lo;
	for (size_t i = 1; i < n; i++) {
		lo = fmin(lo, x[i]);
		hi = fmax(hi, x[i]);
	}
	*spread = hi - lo;
	if (!isfinite(*spread))
		return hct_error(HCT_EDOMAIN, "the spread of the samples overflows a double");
	return HCT_OK;
}

/* Contract in series.h. */
int hct_series_analyse(struct hct_series *s, const struct hct_series_opts *o,
		       struct hct_series_result *r)
{
	int st;
	memset(r, 0, sizeof *r);
	if ((st = hct_series_opts_check(o)))
		return st;
	int status = HCT_OK;
	size_t d = warmup_of(s, o, &r->flags, &status);
	double mean = 0.0;
	if (s->n > d && (st = mean_of(s->x + d, s->n - d, &mean)))
		return st;
	if ((st = spread_of(s->x, s->n, &r->spread)))
		return st;
	if ((st = finish(s->x, s->w, s->n, d, mean, o, r)))
		return st;
	return status;
}

/* Contract in series.h. */
int hct_series_ratio(struct hct_series *num, const struct hct_series *den,
		     const struct hct_series_opts *o, struct hct_series_result *r)
{
	int st;
	memset(r, 0, sizeof *r);
	if ((st = hct_series_opts_check(o)))
		return st;
	if (num->n != den->n)
		return hct_error(HCT_EINVAL, "a ratio needs series sampled together: the numerator "
				 "has %zu samples, the denominator %zu", num->n, den->n);
	/* The denominator first, so that the message left is the
	 * numerator's when both fail. */
	int status = HCT_OK, status2 = HCT_OK;
	unsigned f2 = 0;
	size_t d2 = warmup_of(den, o, &f2, &status2);
	if (status2)
		hct_error_prefix(status2, "the denominator: ");
	size_t d = warmup_of(num, o, &r->flags, &status);
	if (status)
		hct_error_prefix(status, "the numerator: ");
	else
		status = status2;
	r->flags |= f2;
	if (d2 > d)
		d = d2;
	const size_t n = num->n, m = n - d;
	if (m == 0)
		return hct_error(HCT_EDOMAIN, "a ratio of empty series");
	double xm, ym;
	if ((st = mean_of(num->x + d, m, &xm)) || (st = mean_of(den->x + d, m, &ym)))
		return st;
	if (ym == 0.0)
		return hct_error(HCT_EDOMAIN, "the denominator's mean is 0: its ratio is not defined");
	const double q = xm / ym;
	if (!isfinite(q))
		return hct_error(HCT_EDOMAIN, "the ratio of the means (%g / %g) overflows a double",
				 xm, ym);
	double lo = 0.0, hi = 0.0;
	for (size_t i = 0; i < n; i++) {
		const double z = (num->x[i] - q * den->x[i]) / ym;
		lo = i ? fmin(lo, z) : z;
		hi = i ? fmax(hi, z) : z;
	}
	r->spread = hi - lo;
	if (!isfinite(r->spread))
		return hct_error(HCT_EDOMAIN, "the spread of the ratio's samples overflows a double");
	for (size_t i = 0; i < m; i++)
		num->w[i] = (num->x[d + i] - q * den->x[d + i]) / ym;
	if ((st = finish(num->w, num->w, n, d, q, o, r)))
		return st;
	return status;
}

/* Contract in series.h. */
bool hct_series_precise(const struct hct_series_result *r, double rel_tol, size_t min_blocks)
{
	if ((r->flags & HCT_SERIES_SHORT) || r->n < HCT_SERIES_STOP_MIN)
		return false;
	if (r->spread <= rel_tol * fabs(r->mean))
		return true;
	return r->flags == 0 && r->blocks >= min_blocks && r->blocks >= 2 &&
	       r->err <= rel_tol * fabs(r->mean);
}

/* Contract in series.h. */
int hct_series_stop(struct hct_series *s, const struct hct_series_opts *o, double rel_tol,
		    size_t min_blocks, bool *stop, struct hct_series_result *r)
{
	struct hct_series_result tmp;
	if (!r)
		r = &tmp;
	*stop = false;
	if (!isfinite(rel_tol))
		return hct_error(HCT_EINVAL, "series: the relative tolerance is %s: must be finite "
				 "and > 0", hct_nonfinite_name(rel_tol));
	if (!(rel_tol > 0.0))
		return hct_error(HCT_EINVAL, "series: relative tolerance %g: must be > 0", rel_tol);
	if (min_blocks < 2)
		return hct_error(HCT_EINVAL, "series: min_blocks = %zu for the stopping rule: at "
				 "least 2 blocks are needed", min_blocks);
	/* Too short or not yet stationary: r holds the flagged fallback,
	 * which the rule reads (the spread test may pass). */
	int st = hct_series_analyse(s, o, r);
	if (st && st != HCT_ENOCONV)
		return st;
	*stop = hct_series_precise(r, rel_tol, min_blocks);
	return HCT_OK;
}
