/* fuzz_checkpoint.c — libFuzzer harness for the checkpoint reader
 * (lbm/checkpoint.c) as a restart uses it (hct_lbm_sim_restart).
 *
 * The lattice is the one of tests/fuzz/checkpoint.scene (another file
 * with HCT_FUZZ_SCENE), read once.  Each input is written to a temporary
 * file and restored into a fresh simulation; then, so that mutations get
 * past the checksum to the checks behind it, the input is tried again
 * with its checksum (bytes 32..39, see checkpoint.h) made right.  After
 * a successful restart the lattice is observed: a state the reader
 * accepts must not make the observables crash. */
#include "fuzz_common.h"

#include "core/ini.h"
#include "lbm/checkpoint.h"
#include "lbm/lattice.h"
#include "lbm/scene.h"
#include "lbm/sim.h"

enum { HEAD_BYTES = 128 };   /* 40 + 8 * (4 int64 + 7 double), checkpoint.h */

static struct hct_lbm_scene scene;

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
	const char *path = getenv("HCT_FUZZ_SCENE");
	struct hct_ini *ini;
	int st;
	if (!path || !*path)
		path = "tests/fuzz/checkpoint.scene";
	if ((st = hct_ini_alloc(&ini)) || (st = hct_ini_read_file(ini, path)) ||
	    (st = hct_lbm_scene_from_ini(ini, path, &scene)))
		FUZZ_FAIL("%s (run from the top of the source tree, or set HCT_FUZZ_SCENE)",
			  hct_errmsg());
	hct_ini_free(ini);
	/* No stage that writes files: a restart only reads. */
	scene.has_output = false;
	scene.has_checkpoint = false;
	return 0;
}

static void restart(const uint8_t *file, size_t size, const uint8_t *data, size_t dsize)
{
	struct hct_lbm_sim *sim;
	int st;
	hct_error_clear();
	if ((st = hct_lbm_sim_alloc(&sim, &scene, "/tmp")))
		FUZZ_FAIL("hct_lbm_sim_alloc: %s", hct_errmsg());
	hct_error_clear();
	st = hct_lbm_sim_restart(sim, fuzz_tmp_write(file, size));
	fuzz_check_status(st, data, dsize);
	if (st == HCT_OK) {
		struct hct_lbm_obs o;
		hct_lbm_observe(hct_lbm_sim_lattice(sim), &o);
		if (hct_lbm_time(hct_lbm_sim_lattice(sim)) < 0)
			FUZZ_FAIL("restored a negative step");
	}
	hct_lbm_sim_free(sim);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	restart(data, size, data, size);
	if (size < 40)
		return 0;
	uint8_t *fixed = malloc(size);
	if (!fixed)
		FUZZ_FAIL("out of memory for %zu bytes", size);
	memcpy(fixed, data, size);
	uint64_t h = hct_lbm_ckpt_checksum(fixed + 40, size - 40);
	memcpy(fixed + 32, &h, 8);
	if (memcmp(fixed, data, size) != 0)
		restart(fixed, size, fixed, size);
	free(fixed);
	return 0;
}
