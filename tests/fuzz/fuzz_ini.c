/* fuzz_ini.c — libFuzzer harness for the INI reader (core/ini.c).  The
 * input is read as a file (the tools' path, NUL bytes included) and as a
 * string, then every getter is asked for keys the tools' files use
 * (scenes and parameter files), and the sections and unused keys are
 * checked; the same text is also tried as a "section.key=value"
 * override, on the string's INI and on an empty one. */
#include "fuzz_common.h"

#include <math.h>

#include "core/ini.h"

static void ask(struct hct_ini *ini, const uint8_t *data, size_t size)
{
	static const char *const sections[] = {"lattice", "drive", "run", "output",
					       "checkpoint", "twofluid", NULL};
	static const char *const choices[] = {"tube", "slit", "trt", "bgk", NULL};
	static const struct hct_bounds pos = {"value", 0, NAN, true, false};
	double x;
	long n;
	const char *s;
	int c;
	bool b, found;
	int st;

	for (int k = 0; sections[k]; k++) {
		(void)hct_ini_has_section(ini, sections[k]);
		hct_error_clear();
		fuzz_check_status(hct_ini_get_double(ini, sections[k], "tau", &pos, &x, &found),
				  data, size);
		hct_error_clear();
		fuzz_check_status(hct_ini_get_double(ini, sections[k], "e0", NULL, &x, &found),
				  data, size);
		hct_error_clear();
		fuzz_check_status(hct_ini_get_long(ini, sections[k], "W", 1, 1L << 24, &n, &found),
				  data, size);
		hct_error_clear();
		st = hct_ini_get_string(ini, sections[k], "file", &s, &found);
		fuzz_check_status(st, data, size);
		if (!st && found && strnlen(s, 1u << 20) == 1u << 20)
			FUZZ_FAIL("a value longer than 1 MiB");
		hct_error_clear();
		st = hct_ini_get_choice(ini, sections[k], "geometry", choices, &c, &found);
		fuzz_check_status(st, data, size);
		if (!st && found && (c < 0 || c > 3))
			FUZZ_FAIL("choice index %d of 4", c);
		hct_error_clear();
		fuzz_check_status(hct_ini_get_bool(ini, sections[k], "unsafe", &b, &found),
				  data, size);
	}
	/* A required key that is absent. */
	hct_error_clear();
	st = hct_ini_get_double(ini, "run", "no-such-key", NULL, &x, NULL);
	fuzz_check_status(st, data, size);
	if (st == HCT_OK)
		FUZZ_FAIL("an absent required key was found");
	hct_error_clear();
	fuzz_check_status(hct_ini_check_sections(ini, sections), data, size);
	hct_error_clear();
	fuzz_check_status(hct_ini_check_unused(ini), data, size);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *text = fuzz_strdup(data, size);
	struct hct_ini *ini;
	int st;

	hct_error_clear();
	if ((st = hct_ini_alloc(&ini)))
		FUZZ_FAIL("hct_ini_alloc: %s", hct_errmsg());
	st = hct_ini_read_file(ini, fuzz_tmp_write(data, size));
	fuzz_check_status(st, data, size);
	fuzz_check_names(st, fuzz_tmp_path);
	if (st == HCT_OK)
		ask(ini, data, size);
	hct_ini_free(ini);

	if ((st = hct_ini_alloc(&ini)))
		FUZZ_FAIL("hct_ini_alloc: %s", hct_errmsg());
	hct_error_clear();
	st = hct_ini_read_string(ini, text, "fuzz.ini");
	fuzz_check_status(st, data, size);
	fuzz_check_names(st, "fuzz.ini:");
	if (st == HCT_OK) {
		ask(ini, data, size);
		hct_error_clear();
		fuzz_check_status(hct_ini_override(ini, text), data, size);
	}
	hct_ini_free(ini);

	if ((st = hct_ini_alloc(&ini)))
		FUZZ_FAIL("hct_ini_alloc: %s", hct_errmsg());
	hct_error_clear();
	st = hct_ini_override(ini, text);
	fuzz_check_status(st, data, size);
	if (st == HCT_OK)
		ask(ini, data, size);
	hct_ini_free(ini);
	free(text);
	return 0;
}
