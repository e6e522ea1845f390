/* fuzz_scene.c — libFuzzer harness for the scene reader (lbm/lbm_conf.c,
 * lbm/scene.c): the path a scene file takes in hct-lbm up to a validated
 * configuration, without allocating a lattice or running anything.  A
 * refusal names the file (hct-scene(5) promises file, line and key).  An
 * accepted scene must have finite derived quantities and a lattice that
 * hct_lbm_params_check() accepts. */
#include "fuzz_common.h"

#include <math.h>

#include "core/ini.h"
#include "lbm/scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct hct_ini *ini;
	struct hct_lbm_scene sc;
	int st;

	hct_error_clear();
	if ((st = hct_ini_alloc(&ini)))
		FUZZ_FAIL("hct_ini_alloc: %s", hct_errmsg());
	/* The name hct-lbm gives both: the scene's path. */
	const char *path = fuzz_tmp_write(data, size);
	st = hct_ini_read_file(ini, path);
	if (!st)
		st = hct_lbm_scene_from_ini(ini, path, &sc);
	hct_ini_free(ini);
	fuzz_check_status(st, data, size);
	fuzz_check_names(st, path);
	if (st)
		return 0;
	if (!isfinite(sc.nu) || !isfinite(sc.umax) || !isfinite(sc.mach) ||
	    !isfinite(sc.reynolds) || !isfinite(sc.lattice.gx) || !isfinite(sc.lattice.gy))
		FUZZ_FAIL("accepted scene with a non-finite derived quantity: nu %g U_max %g "
			  "Mach %g Re %g g %g", sc.nu, sc.umax, sc.mach, sc.reynolds, sc.lattice.gx);
	hct_error_clear();
	st = hct_lbm_params_check(&sc.lattice);
	fuzz_check_status(st, data, size);
	if (st)
		FUZZ_FAIL("accepted scene whose lattice is refused: %s", hct_errmsg());
	if (sc.has_checkpoint && strnlen(sc.checkpoint.file, sizeof sc.checkpoint.file) ==
	    sizeof sc.checkpoint.file)
		FUZZ_FAIL("checkpoint file name not NUL-terminated");
	hct_error_clear();
	fuzz_check_status(hct_lbm_scene_check(&sc), data, size);
	return 0;
}
