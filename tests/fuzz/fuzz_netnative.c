/* fuzz_netnative.c — libFuzzer harness for the native network reader
 * (net/netread.c, format "hct-network 1"); see fuzz_netread.h. */
#include "fuzz_netread.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	return fuzz_netread(data, size, HCT_NETFORMAT_NATIVE);
}
