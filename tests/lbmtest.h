/* lbmtest.h — what the hct-lbm tests share: a temporary directory for the
 * runs of one test program (cmocka group setup and teardown) and a scene
 * parsed from text as the file "t.scene".  Include after testutil.h. */
#ifndef HCT_TESTS_LBMTEST_H
#define HCT_TESTS_LBMTEST_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/ini.h"
#include "lbm/scene.h"

static char tmpdir[64];

static inline int setup(void **state)
{
	(void)state;
	strcpy(tmpdir, "/tmp/hct-lbm-test.XXXXXX");
	return mkdtemp(tmpdir) ? 0 : -1;
}

static inline int teardown(void **state)
{
	(void)state;
	char cmd[128];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

/* Parse text as scene "t.scene"; returns the status, the scene in *sc. */
static inline int scene(const char *text, struct hct_lbm_scene *sc)
{
	struct hct_ini *ini;
	assert_ok(hct_ini_alloc(&ini));
	int st = hct_ini_read_string(ini, text, "t.scene");
	if (!st)
		st = hct_lbm_scene_from_ini(ini, "t.scene", sc);
	hct_ini_free(ini);
	return st;
}

#endif
