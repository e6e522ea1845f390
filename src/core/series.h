/* series.h — the mean of a correlated time series and its statistical
 * error: warm-up detection, blocking, ratios of means, a stopping rule.
 *
 * A series is a growable array of finite doubles sampled at equal
 * intervals (the observables of a run, one value per sample).  Its
 * analysis has three steps.
 *
 * 1. Warm-up, by the marginal standard error rule (MSER, K. P. White,
 *    Simulation 69, 323 (1997)) on batch means of `batch` samples
 *    (batch = 5 is MSER-5): with Y_1..Y_m the means of consecutive
 *    batches from the first sample on, the warm-up is the d (in batches)
 *    that minimises MSER(d) = sum_{j>d} (Y_j - Ybar_d)^2 / (m - d)^2,
 *    searched over 0 <= d <= m/2, the smallest d on a tie.  A minimum
 *    at the end of that range, d = floor(m/2), means the statistic was
 *    still falling at half the series: the series is not yet stationary
 *    (HCT_ENOCONV, flag HCT_SERIES_TRANSIENT).
 *
 * 2. Blocking (H. Flyvbjerg & H. G. Petersen, J. Chem. Phys. 91, 461
 *    (1989)) of the n' samples left: level k holds n_k = floor(n'/2^k)
 *    means of blocks of 2^k samples (level k+1 averages neighbouring
 *    pairs of level k, an odd last one dropped).  At each level the
 *    standard error of the mean, taken as if the blocks were
 *    independent, is err_k = sqrt(c_k / (n_k - 1)) with c_k the variance
 *    (1/n_k) of the block means; its own uncertainty is
 *    err_k / sqrt(2 (n_k - 1)).  err_k grows with k while the blocks are
 *    correlated and levels off once they are not.  The level kept (the
 *    plateau) is chosen by one of two rules:
 *    - HCT_SERIES_JONSSON (default; M. Jonsson, Phys. Rev. E 98, 043304
 *      (2018)): a test of the hypothesis "the block means of level j and
 *      above are uncorrelated".  With g_k the lag-1 autocovariance
 *      (1/n_k) sum (X_i - Xbar)(X_{i+1} - Xbar) of level k, shifted by
 *      the (n_k - 1) c_k / n_k^2 that it has on average for independent
 *      values, M_j = sum_{k>=j} n_k (g_k + (n_k - 1) c_k / n_k^2)^2 / c_k^2
 *      is about chi-squared with (levels - j) degrees of freedom under
 *      that hypothesis; the level kept is the lowest j whose M_j is
 *      below the (1 - alpha) quantile.
 *    - HCT_SERIES_FP: the lowest level k whose err_k agrees with
 *      err_{k+1} within err_k's uncertainty.
 *    Levels with fewer than 2 blocks do not count.  The level found,
 *    j, still carries a bias: for blocks of b samples, b much longer than
 *    the correlation time, b err_b^2 falls short of its limit by a term
 *    in 1/b (proportional to sum_t t rho(t)); at the level the test
 *    accepts, that bias is of the order of the estimate's own scatter.
 *    With `extrapolate` (the default) it is removed by Richardson
 *    extrapolation from levels j and j+1, err^2 = 2 err_{j+1}^2 - err_j^2,
 *    kept no lower than err_{j+1}; its uncertainty is propagated from
 *    the two levels' (as if independent, which overstates it), and the
 *    error rests on the n_{j+1} blocks of level j+1.  When the level kept
 *    rests on fewer than min_blocks blocks (or no level passes) the
 *    result is flagged HCT_SERIES_FEWBLOCKS and the error is made
 *    conservative: the largest err_k + its uncertainty over the levels
 *    of at least 4 blocks and the plateau's.  A flagged error is never
 *    smaller than the plateau estimate.
 *
 * 3. The mean is that of all n' samples after the warm-up; the
 *    integrated autocorrelation time tau_int = 1/2 + sum_{t>=1} rho(t)
 *    (in samples) follows from err^2 = 2 tau_int s^2 / n', s^2 the
 *    sample variance (tau_int = 1/2 for uncorrelated samples).
 *
 * A ratio of two means (H_r = Q_RBC / Q_T) is linearised (the delta
 * method): r = xbar / ybar, and the error of r is the blocking error of
 * the mean of z_i = (x_i - r y_i) / ybar, a series that carries the
 * time correlations of both and their cross-correlation; its bias,
 * O(1/n'), is neglected.  The warm-up is the longer of the two.  (For
 * c / ybar with c exact the relative error is that of ybar.)
 *
 * The analysis costs O(n) time and uses a workspace kept in the series
 * (grown with it), so it never allocates; two threads may not analyse
 * the same series at once.  A run loop that tests its stopping rule
 * after every sample would spend O(n^2): test every few hundred
 * samples, or each time the series has grown by a fixed fraction.  Values pushed must be finite: a NaN or an
 * infinity is refused with a message and the series left unchanged.
 */
#ifndef HCT_SERIES_H
#define HCT_SERIES_H

#include <stdbool.h>
#include <stddef.h>

/* Fewest samples on which the stopping rule may stop (hct_series_stop). */
#ifndef HCT_SERIES_STOP_MIN
#define HCT_SERIES_STOP_MIN 1024
#endif

/* More levels than a size_t has bits cannot occur. */
#define HCT_SERIES_MAXLEVEL 64

enum hct_series_plateau { HCT_SERIES_JONSSON = 0, HCT_SERIES_FP = 1 };

/* Result flags. */
enum {
	HCT_SERIES_SHORT = 1u << 0,     /* too few samples to analyse */
	HCT_SERIES_TRANSIENT = 1u << 1, /* MSER: not yet stationary */
	HCT_SERIES_FEWBLOCKS = 1u << 2  /* error rests on < min_blocks blocks */
};

struct hct_series_opts {
	size_t batch;       /* MSER batch size, >= 1 (5: MSER-5) */
	bool detect_warmup; /* false: no warm-up (known to be stationary) */
	size_t min_blocks;  /* fewest blocks an unflagged error rests on, >= 2 (16) */
	enum hct_series_plateau plateau; /* JONSSON (default) or FP */
	double alpha;       /* level of Jonsson's test, in (0, 0.5] (0.01) */
	bool extrapolate;   /* the 1/b extrapolation of the plateau (true) */
};

struct hct_series_opts hct_series_opts_default(void);
int hct_series_opts_check(const struct hct_series_opts *o);

/* One blocking level. */
struct hct_series_level {
	size_t block_size;  /* samples per block, 2^k */
	size_t blocks;      /* n_k */
	double err;         /* standard error of the mean if blocks independent */
	double err_err;     /* its uncertainty, err / sqrt(2 (n_k - 1)) */
	double rho1;        /* lag-1 autocorrelation of the block means (0 if constant) */
};

struct hct_series_result {
	double mean;        /* mean of the samples after the warm-up */
	double err;         /* standard error of the mean */
	double err_err;     /* uncertainty of err */
	double tau_int;     /* integrated autocorrelation time, samples */
	size_t n;           /* samples in the series */
	size_t warmup;      /* samples discarded at the start */
	size_t used;        /* n - warmup, the samples averaged */
	size_t blocks;      /* independent blocks err rests on */
	size_t block_size;  /* samples per block */
	unsigned flags;     /* HCT_SERIES_* */
	double spread;      /* max - min of all n samples, warm-up included
			     * (of the linearised samples for a ratio) */
};

struct hct_series;

/* A series with room for capacity samples (it grows past that by
 * doubling; 0 is allowed).  HCT_ENOMEM on failure, *s = NULL. */
int hct_series_alloc(struct hct_series **s, size_t capacity);
void hct_series_free(struct hct_series *s);

/* Append x.  HCT_EINVAL (naming the sample) if x is not finite,
 * HCT_ENOMEM if the series cannot grow; the series is unchanged then. */
int hct_series_push(struct hct_series *s, double x);
/* Append x[0..n-1] (a restart restores its series so), all or none. */
int hct_series_append(struct hct_series *s, const double *x, size_t n);
/* Forget the samples, keep the memory. */
void hct_series_clear(struct hct_series *s);
size_t hct_series_len(const struct hct_series *s);
/* The samples, valid until the next push or append. */
const double *hct_series_data(const struct hct_series *s);

/* The warm-up by MSER (step 1 above): *warmup samples.  HCT_ENOCONV
 * when the series is too short (fewer than 2 min_blocks samples or 4
 * batches) or not yet stationary; *warmup is then the fallback, half
 * the series (0 when too short). */
int hct_series_warmup(const struct hct_series *s, const struct hct_series_opts *o,
		      size_t *warmup);

/* The blocking levels of the samples from first on (step 2 above):
 * lv[0..*nlv-1], lv having room for HCT_SERIES_MAXLEVEL.  HCT_EINVAL if
 * fewer than 2 samples are left; HCT_EDOMAIN if the spread of the
 * samples overflows a double. */
int hct_series_levels(struct hct_series *s, size_t first, struct hct_series_level *lv,
		      size_t *nlv);

/* The whole analysis.  HCT_OK; HCT_ENOCONV (with its message) when the
 * series is too short or not yet stationary: r then holds a fallback,
 * flagged, for a run that must report what it has: the mean of the
 * second half of the series (of all of it when too short) with a
 * conservative error as for FEWBLOCKS; with fewer than 2 samples the
 * mean is the sample (or 0) and err = |mean|.  HCT_EINVAL for bad
 * options, HCT_EDOMAIN if the spread overflows a double.  r never
 * holds a NaN or an infinity. */
int hct_series_analyse(struct hct_series *s, const struct hct_series_opts *o,
		       struct hct_series_result *r);

/* The ratio of the means of num and den, sampled together (the same
 * length): r->mean = xbar / ybar, r->err by the linearised series as
 * above, r->tau_int that of the linearised series.  HCT_EINVAL if the
 * lengths differ, HCT_EDOMAIN if ybar is 0 (or the ratio overflows);
 * HCT_ENOCONV as for hct_series_analyse, with the same fallback.
 * Uses num's workspace. */
int hct_series_ratio(struct hct_series *num, const struct hct_series *den,
		     const struct hct_series_opts *o, struct hct_series_result *r);

/* The stopping rule: *stop is true when the series has at least
 * HCT_SERIES_STOP_MIN samples and either
 * - the relative error err <= rel_tol |mean| rests on at least
 *   min_blocks independent blocks and r carries no flag, or
 * - every sample, from the first (the warm-up included), lies within
 *   rel_tol |mean| of every other: spread <= rel_tol |mean|.
 * The first is the statistical test; it cannot pass on a series that
 * MSER finds drifting, however little, nor on one too short to
 * decorrelate.  The second covers series that vary by less than the
 * tolerance over the whole run (a deterministic, slowly settling
 * observable: its error and its drift are both below the tolerance,
 * whatever the blocking and MSER say); on a noisy series it is always
 * harder to pass than the first, the range of n samples being many
 * standard errors of their mean.  A fluctuation slower than the whole
 * series is seen by neither, and a series not many times longer than
 * its correlation time can pass either by chance, which is what the
 * minimum length is for: on AR(1) series with tau_int = 112 samples and
 * a relative spread of 3.8 % (the red-cell flux of a suspension), tested
 * every 6 to 12 % of growth at rel_tol = 0.02, 32 % stopped before 500
 * samples, with blocking errors 13 times too small, and 6 % stopped more
 * than 2 rel_tol from the true mean; from 1024 samples on, none stopped
 * early and 1 % did so (tau_int = 1000: 7 %).  A mean of 0 stops only with err = 0 or a
 * constant series.  A series not yet analysable gives *stop = false and
 * HCT_OK.  HCT_EINVAL unless rel_tol is finite and > 0 and
 * min_blocks >= 2; other failures of the analysis are passed on.  r (may
 * be NULL) gets the analysis, with its flags: a series stopped by the
 * second rule may carry HCT_SERIES_TRANSIENT or HCT_SERIES_FEWBLOCKS. */
int hct_series_stop(struct hct_series *s, const struct hct_series_opts *o, double rel_tol,
		    size_t min_blocks, bool *stop, struct hct_series_result *r);

/* The same rule on a result already computed. */
bool hct_series_precise(const struct hct_series_result *r, double rel_tol, size_t min_blocks);

#endif
