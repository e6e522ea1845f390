/* fuzz_netflow.c — libFuzzer harness for the NetFlowV2 network.dat reader
 * (net/netread.c); see fuzz_netread.h.  Format detection (auto) is
 * fuzzed here too: an input whose first byte is odd is read as "auto". */
#include "fuzz_netread.h"

#ifdef HCT_FUZZ_SKIP_KNOWN
/* Built with -DHCT_FUZZ_SKIP_KNOWN, the harness passes over inputs with a
 * line starting with a number of 8 digits or more: the count overflows
 * of issue 17, found at once, would otherwise stop every run before it
 * gets deeper.  Not for make fuzz. */
static int known(const uint8_t *d, size_t n)
{
	for (size_t k = 0; k < n; k++) {
		if (k && d[k - 1] != '\n')
			continue;
		while (k < n && (d[k] == ' ' || d[k] == '\t'))
			k++;
		size_t j = k;
		while (j < n && d[j] >= '0' && d[j] <= '9')
			j++;
		if (j - k >= 8)
			return 1;
	}
	return 0;
}
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
#ifdef HCT_FUZZ_SKIP_KNOWN
	if (known(data, size))
		return 0;
#endif
	return fuzz_netread(data, size, size && (data[0] & 1) ? HCT_NETFORMAT_AUTO :
						      HCT_NETFORMAT_NETFLOW);
}
