/* fuzz_netread.h — the body of the two network-file harnesses
 * (fuzz_netnative.c, fuzz_netflow.c): read the input as a stream in one
 * format (a refusal must name the file, netread.h), validate the network
 * as hct-network does, write it in the
 * native format and read that back: the copy must be accepted and hold
 * the same nodes and segments. */
#ifndef HCT_FUZZ_NETREAD_H
#define HCT_FUZZ_NETREAD_H

#include "fuzz_common.h"

#include "net/netread.h"
#include "net/network.h"

static inline FILE *fuzz_memopen(const uint8_t *data, size_t size, char **copy)
{
	/* fmemopen refuses a buffer of size 0: give the empty input one
	 * byte it never reads. */
	*copy = fuzz_strdup(data, size);
	FILE *f = size ? fmemopen(*copy, size, "r") : fopen("/dev/null", "r");
	if (!f)
		FUZZ_FAIL("cannot open the input as a stream");
	return f;
}

static inline void fuzz_network_roundtrip(const struct hct_network *net)
{
	char *buf = NULL;
	size_t len = 0;
	FILE *f = open_memstream(&buf, &len);
	if (!f)
		FUZZ_FAIL("open_memstream");
	hct_error_clear();
	int st = hct_netread_write(f, net, "fuzz\nround trip");
	if (fclose(f) != 0)
		FUZZ_FAIL("fclose of the memory stream");
	if (st)
		FUZZ_FAIL("hct_netread_write: %s", hct_errmsg());
	f = fmemopen(buf, len, "r");
	if (!f)
		FUZZ_FAIL("fmemopen of the written network");
	struct hct_network back;
	struct hct_netread_info info;
	memset(&info, 0, sizeof info);
	hct_error_clear();
	st = hct_netread_stream(f, "written.net", HCT_NETFORMAT_NATIVE, &back, &info);
	fclose(f);
	if (st)
		FUZZ_FAIL("the written network is refused: %s\n%s", hct_errmsg(), buf);
	if (back.nnode != net->nnode || back.nseg != net->nseg)
		FUZZ_FAIL("read back %zu nodes, %zu segments of %zu, %zu", back.nnode, back.nseg,
			  net->nnode, net->nseg);
	hct_network_free(&back);
	free(buf);
}

static inline int fuzz_netread(const uint8_t *data, size_t size, enum hct_netformat fmt)
{
	char *copy;
	FILE *f = fuzz_memopen(data, size, &copy);
	struct hct_network net;
	struct hct_netread_info info;
	memset(&info, 0, sizeof info);
	hct_error_clear();
	int st = hct_netread_stream(f, "fuzz.net", fmt, &net, &info);
	fclose(f);
	free(copy);
	fuzz_check_status(st, data, size);
	fuzz_check_names(st, "fuzz.net:");
	if (st)
		return 0;
	if (strnlen(info.title, sizeof info.title) == sizeof info.title)
		FUZZ_FAIL("title not NUL-terminated");
	hct_error_clear();
	st = hct_network_check(&net, false);
	fuzz_check_status(st, data, size);
	if (st == HCT_OK)
		fuzz_network_roundtrip(&net);
	hct_network_free(&net);
	return 0;
}

#endif
