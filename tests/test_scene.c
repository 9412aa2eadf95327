/* Scene parsing: every kind of bad input gives one line that names the file, the key and what is
 * allowed; good input and --set overrides give the expected values. */
#include <check.h>
#include <string.h>

#include "mpitest.h"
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
    ck_assert_double_eq(sc.dt, 0.5);
    ck_assert_double_eq(sc.density, 10);
    ck_assert_int_eq(sc.collision, MPC_AT_PLUS_A);
    ck_assert_int_eq(sc.grid_shift, 1);
    ck_assert_double_eq_tol(sc.gamma_dot, 2 * 0.1 / 12, 1e-15);
    ck_assert_str_eq(sc.output, "mpcves.h5");
}
END_TEST

START_TEST(overrides_replace_and_add_keys)
{
    char *over[] = {"solvent.dt=0.02", "solvent.collision=at-a", "run.output=x.h5"};
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    ck_assert_int_eq(parse(GOOD, 3, over, &sc, err), 0);
    ck_assert_double_eq(sc.dt, 0.02);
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

int main(void)
{
    Suite *s = suite_create("scene");
    TCase *tc = tcase_create("scene");
    tcase_add_test(tc, good_scene_and_defaults);
    tcase_add_test(tc, overrides_replace_and_add_keys);
    tcase_add_test(tc, bad_inputs_are_named);
    suite_add_tcase(s, tc);
    return unittest_run(s);
}
