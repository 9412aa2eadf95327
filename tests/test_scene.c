/* Scene parsing: every kind of bad input gives one line that names the file, the key and what is
 * allowed; good input and --set overrides give the expected values. */
#include <check.h>
#include <string.h>

#include "mpitest.h"
#include "memory.h"
#include "scene.h"

static const char GOOD[] = "[box]\ncells_x = 30   # length\ncells_y = 12\n"
                           "[solvent]\ndt = 0.5\n[walls]\nvelocity = 0.1\n[run]\nsteps = 100\n"
                           "sample_every = 10\n";

static int parse(const char *text, int nover, char *const *over, mpc_scene *sc, char *err)
{
    return scene_parse("t.ini", text, nover, over, sc, err, MPC_SCENE_ERRLEN);
}

/* Parses GOOD with one line appended and expects failure with all the words in want. */
static void expect_error(const char *extra, int nover, char *const *over, const char *const *want)
{
    char text[2048], err[MPC_SCENE_ERRLEN];
    mpc_scene sc;
    snprintf(text, sizeof text, "%s%s", GOOD, extra);
    ck_assert_int_eq(parse(text, nover, over, &sc, err), -1);
    ck_assert_ptr_null(strchr(err, '\n'));
    for (int i = 0; want[i]; i++)
        ck_assert_msg(strstr(err, want[i]), "message '%s' lacks '%s'", err, want[i]);
}

START_TEST(good_scene_and_defaults)
{
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    ck_assert_int_eq(parse(GOOD, 0, NULL, &sc, err), 0);
    ck_assert_int_eq(sc.cells_x, 30);
    ck_assert_double_eq(sc.derived.dt, 0.5);
    ck_assert_double_eq(sc.density, 10);
    ck_assert_int_eq(sc.collision, MPC_AT_PLUS_A);
    ck_assert_int_eq(sc.grid_shift, 1);
    ck_assert_double_eq_tol(sc.derived.gamma_dot, 2 * 0.1 / 12, 1e-15);
    ck_assert_str_eq(sc.output, "mpcves.h5");
}
END_TEST

START_TEST(overrides_replace_and_add_keys)
{
    char *over[] = {"solvent.dt=0.02", "solvent.collision=at-a", "run.output=x.h5"};
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    ck_assert_int_eq(parse(GOOD, 3, over, &sc, err), 0);
    ck_assert_double_eq(sc.derived.dt, 0.02);
    ck_assert_int_eq(sc.collision, MPC_AT_MINUS_A);
    ck_assert_str_eq(sc.output, "x.h5");
}
END_TEST

START_TEST(bad_inputs_are_named)
{
    expect_error("[solvent]\ndensty = 3\n", 0, NULL,
                 (const char *[]){"t.ini", "unknown key 'densty'", "[solvent]", "density", NULL});
    expect_error("[solvnt]\ndt = 3\n", 0, NULL, (const char *[]){"t.ini", "unknown section [solvnt]", NULL});
    expect_error("[solvent]\nkT = 1.0x\n", 0, NULL,
                 (const char *[]){"t.ini", "kT = '1.0x'", "not a number", NULL});
    expect_error("[solvent]\nkT = nan\n", 0, NULL, (const char *[]){"kT", "not a number", NULL});
    expect_error("[solvent]\ndensity = 0.5\n", 0, NULL,
                 (const char *[]){"t.ini", "density = 0.5", "out of range", "(1, 10000]", NULL});
    char *frac[] = {"box.cells_x=3.5"};
    expect_error("", 1, frac, (const char *[]){"--set box.cells_x", "cells_x = '3.5'", "not an integer", NULL});
    expect_error("[solvent]\ngrid_shift = maybe\n", 0, NULL,
                 (const char *[]){"grid_shift", "true or false", NULL});
    expect_error("[solvent]\ncollision = foo\n", 0, NULL,
                 (const char *[]){"collision = 'foo'", "one of: at+a, at-a, srd", NULL});
    expect_error("[run]\nsteps = 5\n", 0, NULL, (const char *[]){"appears twice", "steps", NULL});
    expect_error("this is not ini\n", 0, NULL, (const char *[]){"t.ini:", "not a 'key = value' line", NULL});
    char *bad_set[] = {"solvent.dt"};
    expect_error("", 1, bad_set, (const char *[]){"--set solvent.dt", "section.key=value", NULL});
    char *bad_val[] = {"solvent.dt=-1"};
    expect_error("", 1, bad_val, (const char *[]){"--set solvent.dt", "out of range", NULL});
    char *no_walls[] = {"walls.enabled=false"};
    expect_error("", 1, no_walls, (const char *[]){"velocity", "needs walls", NULL});
    char *sample[] = {"run.sample_every=1000"};
    expect_error("", 1, sample, (const char *[]){"sample_every = 1000", "steps = 100", NULL});

    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    ck_assert_int_eq(parse("[box]\ncells_x = 3\n[run]\nsteps = 4\n", 0, NULL, &sc, err), -1);
    ck_assert_msg(strstr(err, "required key 'cells_y'") && strstr(err, "[box]"), "%s", err);
}
END_TEST

/* The line parser: the real reason for broken text, and what it accepts. */
START_TEST(parser_tells_the_reason)
{
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    /* a NUL byte is named when the length is passed */
    static const char nul[] = "[box]\ncells_x = 30\ncells_y = 12\n[run]\nsteps = 1\0" "00\n";
    ck_assert_int_eq(scene_parse_text("t.ini", nul, sizeof nul - 1, 0, NULL, &sc, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "t.ini:5: a NUL byte at column 10"), "%s", err);
    /* CR-only and CRLF endings parse like LF, with the right line numbers */
    char text[8192];
    snprintf(text, sizeof text, "%s", GOOD);
    for (char *p = text; *p; p++)
        if (*p == '\n')
            *p = '\r';
    ck_assert_msg(parse(text, 0, NULL, &sc, err) == 0, "%s", err);
    ck_assert_int_eq(sc.cells_y, 12);
    ck_assert_int_eq(parse("[box]\r\ncells_x = 30\r\ncells_y = 1x\r\n", 0, NULL, &sc, err), -1);
    ck_assert_msg(strstr(err, "t.ini:3: [box] cells_y = '1x'"), "%s", err);
    /* a BOM before a first [vesicle] keeps the vesicle */
    snprintf(text, sizeof text, "\xEF\xBB\xBF[vesicle]\nradius = 3\nbeads = 96\nsubsteps = 16\n"
             "area_stiffness = 0.05\n[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndt = 0.015\n"
             "[run]\nsteps = 100\nsample_every = 10\n");
    ck_assert_msg(parse(text, 0, NULL, &sc, err) == 0, "%s", err);
    ck_assert_int_eq(sc.has_vesicle, 1);
    ck_assert_int_eq(sc.beads, 96);
    /* no line-length limit: a 5000-character comment; exponent-form integers */
    snprintf(text, sizeof text, "%s# %04990d\n[run]\n", GOOD, 0);
    ck_assert_msg(parse(text, 0, NULL, &sc, err) == 0, "%s", err);
    char *big[] = {"run.steps=1e15", "run.sample_every=1e9", "run.profile_every=1e9"};
    ck_assert_msg(parse(GOOD, 3, big, &sc, err) == 0, "%s", err);
    ck_assert_int_eq(sc.steps, 1000000000000000L);
    /* indentation is ignored (no continuation lines) */
    ck_assert_msg(parse("[box]\n  cells_x = 30\n\tcells_y = 12\n[run]\n steps = 10\nsample_every = 10\n",
                        0, NULL, &sc, err) == 0, "%s", err);
    ck_assert_int_eq(sc.cells_x, 30);
    char *tiny[] = {"solvent.dt=1e-300"};
    ck_assert_int_eq(parse(GOOD, 1, tiny, &sc, err), -1);
    ck_assert_msg(strstr(err, "mean free path") && strstr(err, "use dt >= 0.0001"), "%s", err);
    const struct {
        const char *extra, *want;
    } bad[] = {
        {"[solvent\ndensity = 10\n", "t.ini:11: section header '[solvent' lacks its closing ']'"},
        {"[vesicel]\n", "t.ini:11: unknown section [vesicel] (did you mean [vesicle]?)"},
        {"[]\n", "t.ini:11: empty section header []"},
        {"[box]\ncells_y = 12\n", "t.ini:12: key 'cells_y' appears twice in [box] (first at line 3)"},
        {"\xEF\xBB\xBF[run]\n", "t.ini:11: a UTF-8 byte-order mark"},
        {"[run]\nseed = \x01\n", "t.ini:12: control character 0x01 at column 8"},
        {"[run]\nsteps = 1e16\n", "steps = 1e16 is out of range; expected an integer in [1, 1000000000000000]"},
        {"[solvent]\ndensity = 10\n", NULL},
        {"[walls]\nvelocity = 1e300\n", "keep v_wall dt <= 1 cell"},
        {"[solvent]\nbody_force = 1e300\n", "body_force = 1e+300 is too strong"},
        {"[solvent]\nkT = 1\n[run]\nseed = 1\n", NULL},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        if (!bad[i].want) /* good extras */
            continue;
        char t2[4096];
        snprintf(t2, sizeof t2, "%s", GOOD);
        /* GOOD sets steps and velocity already: replace rather than duplicate */
        const char *extra = bad[i].extra;
        if (strstr(extra, "steps =") || strstr(extra, "velocity =")) {
            mpc_scene tmp;
            char *o[] = {strstr(extra, "steps") ? "run.steps=1e16" : "walls.velocity=1e300"};
            ck_assert_int_eq(parse(GOOD, 1, o, &tmp, err), -1);
        } else {
            strncat(t2, extra, sizeof t2 - strlen(t2) - 1);
            ck_assert_int_eq(parse(t2, 0, NULL, &sc, err), -1);
        }
        ck_assert_ptr_null(strchr(err, '\n'));
        ck_assert_msg(strstr(err, bad[i].want), "case %zu: '%s' lacks '%s'", i, err, bad[i].want);
    }
}
END_TEST

/* Too few beads, a vesicle wider than the channel, memory of the kept samples. */
START_TEST(vesicle_and_size_limits)
{
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    static const char VES[] = "[box]\ncells_x = 32\ncells_y = 16\n[solvent]\ndt = 0.015\n"
                              "[vesicle]\nradius = 3\nbeads = 96\nsubsteps = 16\n"
                              "area_stiffness = 0.05\n[run]\nsteps = 100\nsample_every = 10\n";
    ck_assert_msg(parse(VES, 0, NULL, &sc, err) == 0, "%s", err);
    char *few[] = {"vesicle.beads=8"};
    ck_assert_int_eq(parse(VES, 1, few, &sc, err), -1);
    ck_assert_msg(strstr(err, "beads = 8 is too few") && strstr(err, "beads >= 38"), "%s", err);
    char *wide[] = {"vesicle.radius=50", "vesicle.beads=700"};
    ck_assert_int_eq(parse(VES, 2, wide, &sc, err), -1);
    ck_assert_msg(strstr(err, "too narrow") && strstr(err, "cells_y >= 91"), "%s", err);
    char *many[] = {"box.cells_x=1000000", "box.cells_y=300"};
    ck_assert_int_eq(parse(GOOD, 2, many, &sc, err), -1);
    ck_assert_msg(strstr(err, "3e+09 particles") && strstr(err, "2147483647"), "%s", err);
    ck_assert_msg(parse(GOOD, 0, NULL, &sc, err) == 0, "%s", err);
    double one = memory_estimate(&sc, 1), two = memory_estimate(&sc, 2);
    ck_assert(one > MPC_RANK_OVERHEAD && two < one);
    ck_assert_int_eq(memory_check(&sc, 2, 2, 1e12, err, sizeof err), 0);
    ck_assert_int_eq(memory_check(&sc, 2, 2, 1e6, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "GiB per rank on 2 ranks"), "%s", err);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scene");
    TCase *tc = tcase_create("scene");
    tcase_add_test(tc, good_scene_and_defaults);
    tcase_add_test(tc, overrides_replace_and_add_keys);
    tcase_add_test(tc, bad_inputs_are_named);
    tcase_add_test(tc, parser_tells_the_reason);
    tcase_add_test(tc, vesicle_and_size_limits);
    suite_add_tcase(s, tc);
    return unittest_run(s);
}
