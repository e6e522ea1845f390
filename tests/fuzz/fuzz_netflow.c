/* fuzz_netflow.c — libFuzzer harness for the NetFlowV2 network.dat reader
 * (net/netread.c); see fuzz_netread.h.  Format detection (auto) is
 * fuzzed here too: an input whose first byte is odd is read as "auto". */
#include "fuzz_netread.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	return fuzz_netread(data, size, size && (data[0] & 1) ? HCT_NETFORMAT_AUTO :
						      HCT_NETFORMAT_NETFLOW);
}
