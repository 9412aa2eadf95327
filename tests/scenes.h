/* scenes.h — building scenes from text in tests. */
#ifndef MPC_TEST_SCENES_H
#define MPC_TEST_SCENES_H

#include <check.h>
#include <stdio.h>

#include "scene.h"

/* Parses text with overrides (NULL-terminated list); fails the test on a parse error. */
static inline mpc_scene test_scene(const char *text, char *const *overrides)
{
    int n = 0;
    while (overrides && overrides[n])
        n++;
    mpc_scene sc;
    char err[MPC_SCENE_ERRLEN];
    int rc = scene_parse("test", text, n, overrides, &sc, err, sizeof err);
    ck_assert_msg(rc == 0, "scene: %s", err);
    return sc;
}

#endif
