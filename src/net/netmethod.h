/* netmethod.h — the network solver's methods (netmethod.c) as type
 * objects: Newton, the fixed point, pseudo-transient continuation and
 * continuation in the phase separation, and the lists the solve tries in
 * turn.  Part of the network solver (netsolver_impl.h); internal to
 * src/net.  Tools name them through network_solve.h. */
#ifndef HCT_NETMETHOD_H
#define HCT_NETMETHOD_H

#include "net/netsolver_impl.h"

struct hct_netmethod {
	const char *name;
	/* The method can run on s (the continuation needs phase separation). */
	bool (*applies)(const struct hct_netsolver *s);
	/* From s's iterate (or its own start), the counts added to sol; *ok
	 * when it converged to opts.tol.  last: no method follows it in the
	 * list (Newton then gets opts.maxiter iterations, else a first
	 * attempt's).  A status for a failure that ends the solve. */
	int (*run)(struct hct_netsolver *s, bool last, struct hct_netsol *sol, bool *ok);
};

/* The methods s tries, in order, into *list (*n of them): opts.method,
 * or the automatic list; *fp_first when that starts with the fixed point
 * (a large network without a previous solution). */
void hct_netmethod_list(const struct hct_netsolver *s, const struct hct_netmethod *const **list,
			size_t *n, bool *fp_first);
/* opts.method holds known methods, each at most once; HCT_EINVAL. */
int hct_netmethod_check(const struct hct_netsolve_opts *o);

#endif
