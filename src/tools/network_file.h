/* network_file.h — the general-network modes of hct-network (hct-network
 * file NET, hct-network generate tree|mesh, and their old spellings
 * --file NET, --generate KIND): reading or generating a network, solving
 * blood flow and red-cell distribution with phase separation
 * (src/net/network_solve.h), and the red-cell delivery against a common
 * inflow hematocrit. */
#ifndef HCT_NETWORK_FILE_H
#define HCT_NETWORK_FILE_H

#include <getopt.h>
#include <stdbool.h>

enum hct_netmode {
	HCT_NETMODE_FILE,      /* argv[0] = "file", the first operand is NET */
	HCT_NETMODE_GENERATE,  /* argv[0] = "generate", the first operand the kind */
	HCT_NETMODE_OPTION     /* argv[0] = the program: --file or --generate */
};

/* Whether argv (the old spellings, no subcommand) names a general
 * network by --file or --generate: one getopt pass over the options of
 * both modes (the tree's given here).  Leaves getopt reset. */
bool hct_network_file_asked(int argc, char **argv, const char *tree_shortopts,
			    const struct option *tree_longopts);

/* The whole mode: parses argv itself; returns the exit status (0, 1 for
 * a failed computation, 2 for bad usage or a bad input file). */
int hct_network_file_main(int argc, char **argv, enum hct_netmode mode);

#endif
