#include "solvent.h"

#include <stdlib.h>
#include <string.h>

#include "error.h"

void solvent_init(mpc_solvent *s, size_t capacity)
{
    memset(s, 0, sizeof *s);
    for (int k = 0; k < MPC_MAX_SPECIES; k++)
        s->mass[k] = 1.0;
    solvent_reserve(s, capacity);
}

void solvent_destroy(mpc_solvent *s)
{
    free(s->x);
    free(s->y);
    free(s->vx);
    free(s->vy);
    free(s->species);
    free(s->x2);
    free(s->y2);
    free(s->vx2);
    free(s->vy2);
    free(s->species2);
    memset(s, 0, sizeof *s);
}

/* The next capacity for n particles: 1.5 times the current one (amortised growth), at least n;
 * no loop, so no count can make it spin. n <= MPC_MAX_PARTICLES keeps every product in range. */
static size_t grown(const mpc_solvent *s, size_t n)
{
    size_t cap = s->capacity ? s->capacity : 64;
    cap += cap / 2 + 1;
    return cap < n ? n : cap;
}

void solvent_reserve(mpc_solvent *s, size_t n)
{
    if (n <= s->capacity && s->x)
        return;
    if (n > (size_t)MPC_MAX_PARTICLES)
        MPC_DIE("%zu solvent particles on one rank is more than the %lld the program handles (a "
                "corrupt count?)", n, MPC_MAX_PARTICLES);
    size_t cap = grown(s, n);
    s->x = mpc_realloc(s->x, cap * sizeof *s->x);
    s->y = mpc_realloc(s->y, cap * sizeof *s->y);
    s->vx = mpc_realloc(s->vx, cap * sizeof *s->vx);
    s->vy = mpc_realloc(s->vy, cap * sizeof *s->vy);
    s->species = mpc_realloc(s->species, cap * sizeof *s->species);
    /* the spare set needs no contents: free and allocate instead of copying */
    double **spare[] = {&s->x2, &s->y2, &s->vx2, &s->vy2};
    for (size_t k = 0; k < sizeof spare / sizeof spare[0]; k++) {
        free(*spare[k]);
        *spare[k] = mpc_malloc(cap * sizeof(double));
    }
    free(s->species2);
    s->species2 = mpc_malloc(cap * sizeof *s->species2);
    s->capacity = cap;
}

int solvent_try_reserve(mpc_solvent *s, size_t n)
{
    if (n <= s->capacity && s->x)
        return 0;
    if (n > (size_t)MPC_MAX_PARTICLES)
        return -1;
    size_t cap = grown(s, n);
    double **arrays[] = {&s->x, &s->y, &s->vx, &s->vy};
    for (int k = 0; k < 4; k++) {
        double *p = realloc(*arrays[k], cap * sizeof(double));
        if (!p)
            return -1; /* the arrays grown so far stay valid; capacity is unchanged */
        *arrays[k] = p;
    }
    unsigned char *sp = realloc(s->species, cap);
    if (!sp)
        return -1;
    s->species = sp;
    /* the binning's out-of-place arrays: capacity covers them too */
    double **spare[] = {&s->x2, &s->y2, &s->vx2, &s->vy2};
    for (int k = 0; k < 4; k++) {
        double *p = realloc(*spare[k], cap * sizeof(double));
        if (!p)
            return -1;
        *spare[k] = p;
    }
    unsigned char *sp2 = realloc(s->species2, cap);
    if (!sp2)
        return -1;
    s->species2 = sp2;
    s->capacity = cap;
    return 0;
}

void solvent_append(mpc_solvent *s, double x, double y, double vx, double vy, int species)
{
    solvent_reserve(s, s->n + 1);
    size_t i = s->n++;
    s->x[i] = x;
    s->y[i] = y;
    s->vx[i] = vx;
    s->vy[i] = vy;
    s->species[i] = (unsigned char)species;
}

void solvent_swap_spare(mpc_solvent *s)
{
    double *t;
    t = s->x, s->x = s->x2, s->x2 = t;
    t = s->y, s->y = s->y2, s->y2 = t;
    t = s->vx, s->vx = s->vx2, s->vx2 = t;
    t = s->vy, s->vy = s->vy2, s->vy2 = t;
    unsigned char *u = s->species;
    s->species = s->species2;
    s->species2 = u;
}

void solvent_remove(mpc_solvent *s, size_t i)
{
    size_t last = --s->n;
    s->x[i] = s->x[last];
    s->y[i] = s->y[last];
    s->vx[i] = s->vx[last];
    s->vy[i] = s->vy[last];
    s->species[i] = s->species[last];
}

double solvent_kinetic_energy(const mpc_solvent *s)
{
    double e = 0;
    for (size_t i = 0; i < s->n; i++)
        e += s->mass[s->species[i]] * (s->vx[i] * s->vx[i] + s->vy[i] * s->vy[i]);
    return 0.5 * e;
}
