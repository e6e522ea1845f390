/* ini.c — INI files for scenes and parameter sets (see ini.h). */
#include "core/ini.h"
#include "core/status.h"

#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct ini_section {
	char *name;
	const char *file;
	int line;
};

struct ini_entry {
	int section;      /* index into sections */
	char *key, *value;
	const char *file; /* interned in files[] */
	int line;
	bool used;
};

struct hct_ini {
	struct ini_section *sec;
	size_t nsec, capsec;
	struct ini_entry *ent;
	size_t nent, capent;
	char **files;
	size_t nfiles;
};

int hct_ini_alloc(struct hct_ini **ini)
{
	if (!(*ini = calloc(1, sizeof **ini)))
		return hct_error(HCT_ENOMEM, "no memory for an INI file");
	return HCT_OK;
}

void hct_ini_free(struct hct_ini *ini)
{
	if (!ini)
		return;
	for (size_t i = 0; i < ini->nsec; i++)
		free(ini->sec[i].name);
	for (size_t i = 0; i < ini->nent; i++) {
		free(ini->ent[i].key);
		free(ini->ent[i].value);
	}
	for (size_t i = 0; i < ini->nfiles; i++)
		free(ini->files[i]);
	free(ini->sec);
	free(ini->ent);
	free(ini->files);
	free(ini);
}

static const char *intern_file(struct hct_ini *ini, const char *name)
{
	char **f = realloc(ini->files, (ini->nfiles + 1) * sizeof *f);
	if (!f)
		return NULL;
	ini->files = f;
	if (!(f[ini->nfiles] = strdup(name)))
		return NULL;
	return f[ini->nfiles++];
}

static int find_section(const struct hct_ini *ini, const char *name)
{
	for (size_t i = 0; i < ini->nsec; i++)
		if (strcmp(ini->sec[i].name, name) == 0)
			return (int)i;
	return -1;
}

static struct ini_entry *find_entry(const struct hct_ini *ini, int sec, const char *key)
{
	for (size_t i = 0; i < ini->nent; i++)
		if (ini->ent[i].section == sec && strcmp(ini->ent[i].key, key) == 0)
			return &ini->ent[i];
	return NULL;
}

static int add_section(struct hct_ini *ini, const char *name, const char *file, int line)
{
	if (ini->nsec == ini->capsec) {
		size_t cap = ini->capsec ? 2 * ini->capsec : 8;
		struct ini_section *s = realloc(ini->sec, cap * sizeof *s);
		if (!s)
			return -1;
		ini->sec = s;
		ini->capsec = cap;
	}
	if (!(ini->sec[ini->nsec].name = strdup(name)))
		return -1;
	ini->sec[ini->nsec].file = file;
	ini->sec[ini->nsec].line = line;
	return (int)ini->nsec++;
}

static int add_entry(struct hct_ini *ini, int sec, const char *key, const char *value,
		     const char *file, int line)
{
	if (ini->nent == ini->capent) {
		size_t cap = ini->capent ? 2 * ini->capent : 16;
		struct ini_entry *e = realloc(ini->ent, cap * sizeof *e);
		if (!e)
			return hct_error(HCT_ENOMEM, "no memory for INI entries");
		ini->ent = e;
		ini->capent = cap;
	}
	struct ini_entry *e = &ini->ent[ini->nent];
	e->section = sec;
	e->key = strdup(key);
	e->value = strdup(value);
	e->file = file;
	e->line = line;
	e->used = false;
	if (!e->key || !e->value) {
		free(e->key);
		free(e->value);
		return hct_error(HCT_ENOMEM, "no memory for INI entries");
	}
	ini->nent++;
	return HCT_OK;
}

static char *trim(char *s)
{
	char *e;
	while (isspace((unsigned char)*s))
		s++;
	e = s + strlen(s);
	while (e > s && isspace((unsigned char)e[-1]))
		*--e = '\0';
	return s;
}

static bool valid_name(const char *s)
{
	if (!*s)
		return false;
	for (; *s; s++)
		if (!isalnum((unsigned char)*s) && *s != '_' && *s != '-')
			return false;
	return true;
}

/* Strip a comment that starts a line or follows a blank. */
static void strip_comment(char *s)
{
	for (char *p = s; *p; p++)
		if ((*p == '#' || *p == ';') && (p == s || isspace((unsigned char)p[-1]))) {
			*p = '\0';
			return;
		}
}

static int parse_line(struct hct_ini *ini, char *raw, const char *file, int line, int *cur)
{
	char *s;
	strip_comment(raw);
	s = trim(raw);
	if (*s == '\0')
		return HCT_OK;
	if (*s == '[') {
		char *close = strchr(s, ']');
		if (!close || close[1] != '\0')
			return hct_error(HCT_ESYNTAX, "%s:%d: malformed section header '%s'",
					 file, line, s);
		*close = '\0';
		char *name = trim(s + 1);
		if (!valid_name(name))
			return hct_error(HCT_ESYNTAX, "%s:%d: bad section name '%s'", file, line, name);
		int prev = find_section(ini, name);
		if (prev >= 0)
			return hct_error(HCT_ESYNTAX, "%s:%d: [%s]: duplicate section (first at %s:%d)",
					 file, line, name, ini->sec[prev].file, ini->sec[prev].line);
		if ((*cur = add_section(ini, name, file, line)) < 0)
			return hct_error(HCT_ENOMEM, "no memory for INI sections");
		return HCT_OK;
	}
	char *eq = strchr(s, '=');
	if (!eq)
		return hct_error(HCT_ESYNTAX, "%s:%d: expected 'key = value' or '[section]', got '%s'",
				 file, line, s);
	*eq = '\0';
	char *key = trim(s), *value = trim(eq + 1);
	if (!valid_name(key))
		return hct_error(HCT_ESYNTAX, "%s:%d: bad key name '%s'", file, line, key);
	if (*cur < 0)
		return hct_error(HCT_ESYNTAX, "%s:%d: %s: key outside any [section]", file, line, key);
	if (*value == '\0')
		return hct_error(HCT_ESYNTAX, "%s:%d: [%s] %s: empty value", file, line,
				 ini->sec[*cur].name, key);
	struct ini_entry *prev = find_entry(ini, *cur, key);
	if (prev)
		return hct_error(HCT_ESYNTAX, "%s:%d: [%s] %s: duplicate key (first at line %d)",
				 file, line, ini->sec[*cur].name, key, prev->line);
	return add_entry(ini, *cur, key, value, file, line);
}

int hct_ini_read_string(struct hct_ini *ini, const char *text, const char *name)
{
	const char *file = intern_file(ini, name);
	char *buf = strdup(text);
	int st = HCT_OK, line = 0, cur = -1;
	if (!file || !buf) {
		free(buf);
		return hct_error(HCT_ENOMEM, "no memory for an INI file");
	}
	for (char *p = buf, *nl; p && !st; p = nl) {
		nl = strchr(p, '\n');
		if (nl)
			*nl++ = '\0';
		line++;
		st = parse_line(ini, p, file, line, &cur);
	}
	free(buf);
	return st;
}

int hct_ini_read_file(struct hct_ini *ini, const char *path)
{
	FILE *f = fopen(path, "r");
	char *text = NULL;
	size_t len = 0, cap = 0, nr;
	int st;
	if (!f)
		return hct_error(HCT_EIO, "%s: cannot open: %s", path, strerror(errno));
	do {
		if (cap - len < 4096) {
			char *t = realloc(text, cap = cap ? 2 * cap : 8192);
			if (!t) {
				free(text);
				fclose(f);
				return hct_error(HCT_ENOMEM, "%s: no memory", path);
			}
			text = t;
		}
		nr = fread(text + len, 1, cap - len - 1, f);
		len += nr;
	} while (nr > 0);
	if (ferror(f)) {
		free(text);
		fclose(f);
		return hct_error(HCT_EIO, "%s: read error", path);
	}
	fclose(f);
	text[len] = '\0';
	if (strlen(text) != len) {
		free(text);
		return hct_error(HCT_ESYNTAX, "%s: contains a NUL byte: not a text file", path);
	}
	st = hct_ini_read_string(ini, text, path);
	free(text);
	return st;
}

int hct_ini_override(struct hct_ini *ini, const char *assignment)
{
	const char *dot = strchr(assignment, '.'), *eq = strchr(assignment, '=');
	if (!dot || !eq || dot > eq)
		return hct_error(HCT_EINVAL, "-s '%s': expected section.key=value", assignment);
	char sec[128], key[128];
	size_t ls = (size_t)(dot - assignment), lk = (size_t)(eq - dot - 1);
	if (ls == 0 || ls >= sizeof sec || lk == 0 || lk >= sizeof key)
		return hct_error(HCT_EINVAL, "-s '%s': expected section.key=value", assignment);
	memcpy(sec, assignment, ls);
	sec[ls] = '\0';
	memcpy(key, dot + 1, lk);
	key[lk] = '\0';
	const char *value = eq + 1;
	if (!valid_name(sec) || !valid_name(key))
		return hct_error(HCT_EINVAL, "-s '%s': expected section.key=value", assignment);
	if (*value == '\0')
		return hct_error(HCT_EINVAL, "-s '%s': no value for %s.%s", assignment, sec, key);
	const char *file = intern_file(ini, "-s");
	if (!file)
		return hct_error(HCT_ENOMEM, "no memory");
	int s = find_section(ini, sec);
	if (s < 0 && (s = add_section(ini, sec, file, 0)) < 0)
		return hct_error(HCT_ENOMEM, "no memory");
	struct ini_entry *e = find_entry(ini, s, key);
	if (!e)
		return add_entry(ini, s, key, value, file, 0);
	char *v = strdup(value);
	if (!v)
		return hct_error(HCT_ENOMEM, "no memory");
	free(e->value);
	e->value = v;
	e->file = file;
	e->line = 0;
	return HCT_OK;
}

bool hct_ini_has_section(const struct hct_ini *ini, const char *section)
{
	return find_section(ini, section) >= 0;
}

/* Look a key up and mark it used; NULL when absent and optional. */
static int lookup(struct hct_ini *ini, const char *section, const char *key,
		  struct ini_entry **e, bool *found)
{
	int s = find_section(ini, section);
	*e = s >= 0 ? find_entry(ini, s, key) : NULL;
	if (*e)
		(*e)->used = true;
	if (found)
		*found = *e != NULL;
	else if (!*e && s >= 0 && ini->sec[s].line > 0)
		return hct_error(HCT_ESYNTAX, "%s:%d: [%s] %s: missing required key",
				 ini->sec[s].file, ini->sec[s].line, section, key);
	else if (!*e)
		return hct_error(HCT_ESYNTAX, "%s: [%s] %s: missing required key",
				 ini->nfiles ? ini->files[0] : "(input)", section, key);
	return HCT_OK;
}

static int entry_error(const struct hct_ini *ini, const struct ini_entry *e, int st)
{
	if (e->line > 0)
		return hct_error_prefix(HCT_ESYNTAX, "%s:%d: [%s] %s: ", e->file, e->line,
					ini->sec[e->section].name, e->key);
	return hct_error_prefix(HCT_ESYNTAX, "-s %s.%s: ", ini->sec[e->section].name, e->key);
	(void)st;
}

int hct_ini_get_double(struct hct_ini *ini, const char *section, const char *key,
		       const struct hct_bounds *b, double *out, bool *found)
{
	struct ini_entry *e;
	double x;
	int st = lookup(ini, section, key, &e, found);
	if (st || !e)
		return st;
	if ((st = hct_parse_double(e->value, &x)))
		return entry_error(ini, e, st);
	if (b) {
		struct hct_bounds bb = *b;
		bb.name = "value";
		if ((st = hct_check_value(x, &bb)))
			return entry_error(ini, e, st);
	}
	*out = x;
	return HCT_OK;
}

int hct_ini_get_long(struct hct_ini *ini, const char *section, const char *key,
		     long lo, long hi, long *out, bool *found)
{
	struct ini_entry *e;
	long x;
	int st = lookup(ini, section, key, &e, found);
	if (st || !e)
		return st;
	if ((st = hct_parse_long(e->value, &x)))
		return entry_error(ini, e, st);
	if (x < lo || x > hi) {
		hct_error(HCT_EINVAL, "%ld is outside %ld..%ld", x, lo, hi);
		return entry_error(ini, e, HCT_EINVAL);
	}
	*out = x;
	return HCT_OK;
}

int hct_ini_get_string(struct hct_ini *ini, const char *section, const char *key,
		       const char **out, bool *found)
{
	struct ini_entry *e;
	int st = lookup(ini, section, key, &e, found);
	if (st || !e)
		return st;
	*out = e->value;
	return HCT_OK;
}

int hct_ini_get_choice(struct hct_ini *ini, const char *section, const char *key,
		       const char *const *choices, int *out, bool *found)
{
	struct ini_entry *e;
	char list[256] = "";
	int st = lookup(ini, section, key, &e, found);
	if (st || !e)
		return st;
	for (int i = 0; choices[i]; i++) {
		if (strcmp(e->value, choices[i]) == 0) {
			*out = i;
			return HCT_OK;
		}
		size_t l = strlen(list);
		snprintf(list + l, sizeof list - l, "%s%s", i ? "|" : "", choices[i]);
	}
	hct_error(HCT_EINVAL, "'%s' is not one of %s", e->value, list);
	return entry_error(ini, e, HCT_EINVAL);
}

int hct_ini_get_bool(struct hct_ini *ini, const char *section, const char *key,
		     bool *out, bool *found)
{
	static const char *const words[] = {"no", "yes", "false", "true", "0", "1", NULL};
	int i, st = hct_ini_get_choice(ini, section, key, words, &i, found);
	if (st == HCT_OK && (!found || *found))
		*out = i % 2 == 1;
	return st;
}

int hct_ini_error(const struct hct_ini *ini, const char *section, const char *key, int st,
		  const char *fmt, ...)
{
	const char *first = ini->nfiles ? ini->files[0] : "(input)";
	int s = find_section(ini, section);
	const struct ini_entry *e = s >= 0 && key ? find_entry(ini, s, key) : NULL;
	va_list ap;
	va_start(ap, fmt);
	hct_verror(st, fmt, ap);
	va_end(ap);
	if (e && e->line > 0)
		return hct_error_prefix(st, "%s:%d: [%s] %s: ", e->file, e->line, section, key);
	if (e)
		return hct_error_prefix(st, "-s %s.%s: ", section, key);
	if (key)
		return hct_error_prefix(st, "%s: [%s] %s: ", first, section, key);
	if (s >= 0 && ini->sec[s].line > 0)
		return hct_error_prefix(st, "%s:%d: [%s]: ", ini->sec[s].file, ini->sec[s].line,
					section);
	if (s >= 0)
		return hct_error_prefix(st, "-s: [%s]: ", section);
	return hct_error_prefix(st, "%s: [%s]: ", first, section);
}

const char *hct_ini_where(const struct hct_ini *ini, const char *section, const char *key,
			  char *buf, size_t size)
{
	int s = find_section(ini, section);
	const struct ini_entry *e = s >= 0 ? find_entry(ini, s, key) : NULL;
	if (!e)
		snprintf(buf, size, "%s", "");
	else if (e->line > 0)
		snprintf(buf, size, "%s:%d", e->file, e->line);
	else
		snprintf(buf, size, "%s", "-s");
	return buf;
}

int hct_ini_check_sections(const struct hct_ini *ini, const char *const *known)
{
	for (size_t i = 0; i < ini->nsec; i++) {
		bool ok = false;
		for (int k = 0; known[k] && !ok; k++)
			ok = strcmp(ini->sec[i].name, known[k]) == 0;
		if (!ok) {
			if (ini->sec[i].line > 0)
				return hct_error(HCT_ESYNTAX, "%s:%d: [%s]: unknown section",
						 ini->sec[i].file, ini->sec[i].line, ini->sec[i].name);
			return hct_error(HCT_ESYNTAX, "-s: [%s]: unknown section", ini->sec[i].name);
		}
	}
	return HCT_OK;
}

int hct_ini_check_unused(const struct hct_ini *ini)
{
	for (size_t i = 0; i < ini->nent; i++) {
		const struct ini_entry *e = &ini->ent[i];
		if (e->used)
			continue;
		if (e->line > 0)
			return hct_error(HCT_ESYNTAX, "%s:%d: [%s] %s: unknown key", e->file,
					 e->line, ini->sec[e->section].name, e->key);
		return hct_error(HCT_ESYNTAX, "-s %s.%s: unknown key",
				 ini->sec[e->section].name, e->key);
	}
	return HCT_OK;
}
