/* sweep_file.c — see sweep_file.h. */
#include "sweep_file.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"
#include "memory.h"
#include "scene.h"

const char *const SWEEP_KEYS[SK_COUNT] = {"base",         "ranks",     "time_limit",
                                          "target_error", "min_steps", "replicas",
                                          "reference",    "checkpoint_every", "reference_error",
                                          "launcher"};
static const char SWEEP_KEY_LIST[] = "base, ranks, time_limit, target_error, min_steps, replicas, "
                                     "reference, checkpoint_every, reference_error, launcher";

void sweep_fail(sweep_spec *sp, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    mpc_keep_first_error(&sp->failed, sp->err, sp->errlen, fmt, ap);
    va_end(ap);
}

/* A [sweep] number in [min, max], in the scene's syntax. */
static int parse_long(const char *s, long min, long max, long *out)
{
    double v;
    if (scene_parse_number(s, 1, &v) || v < (double)min || v > (double)max)
        return -1;
    *out = (long)v;
    return 0;
}

static int parse_real(const char *s, double min, double max, double *out)
{
    double v;
    if (scene_parse_number(s, 0, &v) || v < min || v > max)
        return -1;
    *out = v;
    return 0;
}

static void set_sweep_key(sweep_spec *sp, const char *key, const char *value, int line)
{
    const char *p = sp->path;
    int k = 0;
    while (k < SK_COUNT && strcmp(SWEEP_KEYS[k], key))
        k++;
    if (k == SK_COUNT) {
        sweep_fail(sp, "%s:%d: unknown key '%.60s' in [sweep]; the keys of [sweep] are: %s", p, line,
                   key, SWEEP_KEY_LIST);
        return;
    }
    if (sp->line[k]) {
        sweep_fail(sp, "%s:%d: key '%s' appears twice in [sweep] (first at line %d); keep one", p, line,
                   key, sp->line[k]);
        return;
    }
    sp->line[k] = line;
    if (!*value) {
        sweep_fail(sp, "%s:%d: [sweep] %s has no value; write '%s = ...'", p, line, key, key);
        return;
    }
    long l = 0;
    switch (k) {
    case SK_BASE: { /* relative to the sweep file's directory */
        const char *slash = value[0] == '/' ? NULL : strrchr(sp->path, '/');
        int n = slash ? snprintf(sp->base, sizeof sp->base, "%.*s/%s", (int)(slash - sp->path), sp->path, value)
                      : snprintf(sp->base, sizeof sp->base, "%s", value);
        if (n < 0 || (size_t)n >= sizeof sp->base)
            sweep_fail(sp, "%s:%d: [sweep] base is too long", p, line);
        break;
    }
    case SK_RANKS:
        if (parse_long(value, 1, 1 << 20, &l))
            sweep_fail(sp, "%s:%d: [sweep] ranks = '%.60s' is not a whole number of ranks in [1, %d]; "
                           "e.g. ranks = 8", p, line, value, 1 << 20);
        sp->ranks = (int)l;
        break;
    case SK_TIME:
        if (parse_real(value, 0, 1e5, &sp->time_limit))
            sweep_fail(sp, "%s:%d: [sweep] time_limit = '%.60s' is not a number of hours in [0, 1e5] "
                           "(0: no limit); e.g. time_limit = 24", p, line, value);
        break;
    case SK_TARGET:
        if (snprintf(sp->target_error, sizeof sp->target_error, "%s", value) >=
            (int)sizeof sp->target_error)
            sweep_fail(sp, "%s:%d: [sweep] target_error is longer than %zu characters", p, line,
                       sizeof sp->target_error - 1);
        break;
    case SK_MIN_STEPS:
    case SK_CKPT:
        if (parse_long(value, 0, 1000000000000000L, &l))
            sweep_fail(sp, "%s:%d: [sweep] %s = '%.60s' is not a whole number of steps >= 0", p, line,
                       key, value);
        *(k == SK_CKPT ? &sp->checkpoint_every : &sp->min_steps) = l;
        break;
    case SK_REPLICAS:
        if (parse_long(value, 1, 10000, &l))
            sweep_fail(sp, "%s:%d: [sweep] replicas = '%.60s' is not a whole number in [1, 10000] (runs "
                           "of each point with seeds 1..N)", p, line, value);
        sp->replicas = (int)l;
        break;
    case SK_REF_ERROR:
        if (parse_real(value, 1e-6, 0.5, &sp->reference_error))
            sweep_fail(sp, "%s:%d: [sweep] reference_error = '%.60s' is not a relative error in "
                           "[1e-6, 0.5]; e.g. reference_error = 0.003 (0.3 %%)", p, line, value);
        break;
    case SK_LAUNCHER:
        if (snprintf(sp->launcher, sizeof sp->launcher, "%s", value) >= (int)sizeof sp->launcher)
            sweep_fail(sp, "%s:%d: [sweep] launcher is longer than %zu characters", p, line,
                       sizeof sp->launcher - 1);
        break;
    case SK_REFERENCE:
        if (!strcmp(value, "true"))
            sp->reference = 1;
        else if (!strcmp(value, "false"))
            sp->reference = 0;
        else
            sweep_fail(sp, "%s:%d: [sweep] reference = '%.60s' is not true or false", p, line, value);
        break;
    }
}

/* `k1 [k2 ...] = entry, entry, ...`: one axis. */
static void add_axis(sweep_spec *sp, char *keys, char *values, int line)
{
    const char *p = sp->path;
    if (sp->naxes == SWEEP_MAX_AXES) {
        sweep_fail(sp, "%s:%d: more than %d [vary] lines; join keys that change together", p, line,
                   SWEEP_MAX_AXES);
        return;
    }
    sweep_axis *ax = &sp->axis[sp->naxes];
    memset(ax, 0, sizeof *ax);
    ax->line = line;
    for (char *tok = strtok(keys, " \t"); tok; tok = strtok(NULL, " \t")) {
        if (ax->nkeys == SWEEP_MAX_LINKED) {
            sweep_fail(sp, "%s:%d: more than %d keys on one [vary] line", p, line, SWEEP_MAX_LINKED);
            return;
        }
        ax->key[ax->nkeys++] = mpc_strdup(tok);
    }
    sp->naxes++; /* owned from here on, freed with the spec */
    if (!*values) {
        sweep_fail(sp, "%s:%d: [vary] %s has no values; write e.g. '%s = 1, 2, 3'", p, line,
                   ax->key[0], ax->key[0]);
        return;
    }
    int entries = 1;
    for (const char *c = values; *c; c++)
        entries += *c == ',';
    ax->value = mpc_calloc((size_t)entries * (size_t)ax->nkeys, sizeof *ax->value);
    char *save = values;
    for (int e = 0; e < entries; e++) {
        char *comma = strchr(save, ',');
        if (comma)
            *comma = '\0';
        char *entry = save;
        save = comma ? comma + 1 : save + strlen(save);
        scene_strip_line(entry);
        if (!*entry) {
            sweep_fail(sp, "%s:%d: [vary] %s: value %d of the list is empty (two commas, or one at "
                           "an end?)", p, line, ax->key[0], e + 1);
            return;
        }
        int got = 0;
        char *tokens = entry;
        for (char *tok = strtok(tokens, " \t"); tok; tok = strtok(NULL, " \t")) {
            if (got < ax->nkeys)
                ax->value[e * ax->nkeys + got] = mpc_strdup(tok);
            got++;
        }
        if (got != ax->nkeys) {
            if (ax->nkeys == 1)
                sweep_fail(sp, "%s:%d: [vary] %s: value %d has spaces in it; separate the values with "
                               "commas", p, line, ax->key[0], e + 1);
            else
                sweep_fail(sp, "%s:%d: [vary] value %d gives %d value%s for the %d keys of the line "
                               "(one each, separated by spaces; the entries by commas)", p, line, e + 1,
                           got, got == 1 ? "" : "s", ax->nkeys);
            return;
        }
        ax->nvalues++;
    }
}

void sweep_parse(sweep_spec *sp, char *text, size_t len)
{
    const char *p = sp->path;
    char section[16] = "";
    char *s = text, *end = text + len;
    if (len >= 3 && !memcmp(s, "\xEF\xBB\xBF", 3))
        s += 3;
    for (int n = 1; s < end && !sp->failed; n++) {
        char *e = s;
        while (e < end && *e != '\n' && *e != '\r')
            e++;
        char *next = e + (e < end && *e == '\r' && e + 1 < end && e[1] == '\n' ? 2 : 1);
        for (char *q = s; q < e; q++)
            if (((unsigned char)*q < 0x20 && *q != '\t') || *q == 0x7F) {
                sweep_fail(sp, "%s:%d: control character 0x%02X at column %d; the sweep file must be "
                               "plain text", p, n, (unsigned char)*q, (int)(q - s) + 1);
                return;
            }
        *e = '\0';
        scene_strip_line(s);
        if (!*s) {
            s = next;
            continue;
        }
        if (s[0] == '[') {
            char *close = strchr(s, ']');
            if (!close || close[1]) {
                sweep_fail(sp, "%s:%d: '%.60s' is not a section header; write [sweep] or [vary] on a "
                               "line of its own", p, n, s);
                return;
            }
            *close = '\0';
            char *name = s + 1;
            scene_strip_line(name);
            if (strcmp(name, "sweep") && strcmp(name, "vary")) {
                sweep_fail(sp, "%s:%d: unknown section [%.60s]; a sweep file has [sweep] and [vary]",
                           p, n, name);
                return;
            }
            snprintf(section, sizeof section, "%s", name);
            s = next;
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq) {
            sweep_fail(sp, "%s:%d: '%.60s' is not a 'key = value' line, a [section] header or a "
                           "comment (# or ;)", p, n, s);
            return;
        }
        *eq = '\0';
        char *key = s, *value = eq + 1;
        scene_strip_line(key);
        scene_strip_line(value);
        if (!*key)
            sweep_fail(sp, "%s:%d: '= %.60s' has no key; write 'key = value'", p, n, value);
        else if (!*section)
            sweep_fail(sp, "%s:%d: key '%.60s' comes before any [section] header; put it under [sweep] "
                           "or [vary]", p, n, key);
        else if (!strcmp(section, "sweep") && scene_unquote(value)) /* as a scene value */
            sweep_fail(sp, "%s:%d: [sweep] %s = %.60s opens a quote that it does not close; close it "
                           "or drop it", p, n, key, value);
        else if (!strcmp(section, "sweep"))
            set_sweep_key(sp, key, value, n);
        else
            add_axis(sp, key, value, n);
        s = next;
    }
}

void sweep_spec_free(sweep_spec *sp)
{
    for (int a = 0; a < sp->naxes; a++) {
        sweep_axis *ax = &sp->axis[a];
        for (int k = 0; k < ax->nkeys; k++)
            free(ax->key[k]);
        for (int v = 0; ax->value && v < ax->nvalues * ax->nkeys; v++)
            free(ax->value[v]);
        free(ax->value);
    }
}
