#include "vesicle.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "error.h"

void vesicle_init(mpc_vesicle *v, const mpc_scene *sc, const mpc_comm *comm, gsl_rng *owner_rng,
                  double (*flow)(const mpc_scene *, double))
{
    memset(v, 0, sizeof *v);
    v->comm = comm;
    v->rank = comm->rank;
    v->owner = 0;
    int n = sc->beads;
    mpc_membrane *m = &v->mem;
    membrane_init(m, n);
    membrane_ellipse(m, sc->radius, sc->reduced_area, sc->derived.x0, sc->derived.y0);
    m->mass = sc->bead_mass;
    m->kappa_h = sc->bond_stiffness * sc->kT;
    m->kappa = sc->derived.kappa;
    m->kappa_s = sc->area_stiffness * sc->kT;
    m->s0 = sc->derived.s0;
    m->r0 = sc->derived.r0;
    v->nsub = sc->substeps;
    v->dtp = sc->dt / sc->substeps;
    v->rv = sc->derived.rv;
    v->lx = sc->cells_x;
    v->ly = sc->walls_enabled ? sc->cells_y : 0;
    v->dt = sc->dt;
    v->coupling = sc->coupling;
    v->share = mpc_malloc(4 * (size_t)n * sizeof(double));
    v->dp = mpc_calloc(2 * (size_t)n, sizeof(double));
    if (v->rank == v->owner) {
        double sd = sqrt(sc->kT / m->mass), mx = 0, my = 0;
        for (int i = 0; i < n; i++) {
            m->vx[i] = gsl_ran_gaussian_ziggurat(owner_rng, sd);
            m->vy[i] = gsl_ran_gaussian_ziggurat(owner_rng, sd);
            mx += m->vx[i] / n;
            my += m->vy[i] / n;
        }
        for (int i = 0; i < n; i++) {
            m->vx[i] += flow(sc, m->y[i]) - mx;
            m->vy[i] -= my;
        }
        membrane_forces(m, NULL);
    }
    vesicle_share(v);
}

void vesicle_destroy(mpc_vesicle *v)
{
    membrane_destroy(&v->mem);
    bead_grid_destroy(&v->grid);
    free(v->share);
    free(v->dp);
    free(v->meets);
    memset(v, 0, sizeof *v);
}

void vesicle_md(mpc_vesicle *v, const mpc_geometry *geo, mpc_wall_momentum *dp)
{
    if (v->rank != v->owner)
        return;
    membrane_verlet(&v->mem, v->dtp, v->nsub, geo, dp);
}

void vesicle_share(mpc_vesicle *v)
{
    mpc_membrane *m = &v->mem;
    size_t n = (size_t)m->n;
    if (v->rank == v->owner) {
        memcpy(v->share, m->x, n * sizeof(double));
        memcpy(v->share + n, m->y, n * sizeof(double));
        memcpy(v->share + 2 * n, m->vx, n * sizeof(double));
        memcpy(v->share + 3 * n, m->vy, n * sizeof(double));
    }
    comm_bcast(v->comm, v->share, 4 * n * sizeof(double), v->owner);
    if (v->rank != v->owner) {
        memcpy(m->x, v->share, n * sizeof(double));
        memcpy(m->y, v->share + n, n * sizeof(double));
        memcpy(m->vx, v->share + 2 * n, n * sizeof(double));
        memcpy(m->vy, v->share + 3 * n, n * sizeof(double));
    }
    bead_grid_build_margin(&v->grid, m, v->rv,
                           v->coupling == MPC_COUPLING_NORMAL ? COUPLE_RETURN_REACH * v->rv : v->rv,
                           v->lx);
}

/* Whether this rank's slab [col0, col0 + ncols) (lab x within half a cell of it, by the grid
 * shift) can hold a particle inside the beads' box. */
static int slab_meets_box(const mpc_vesicle *v, int col0, int ncols)
{
    const mpc_bead_grid *g = &v->grid;
    double lo = col0 - 1.0, hi = col0 + ncols + 1.0, w = g->nx * g->h;
    for (int k = -1; k <= 1; k++) {
        /* the box's x-range [x0, x0 + w) imaged into the lab frame [0, lx) */
        double b0 = g->x0 - v->lx * floor(g->x0 / v->lx) + k * v->lx;
        if (b0 < hi && b0 + w > lo)
            return 1;
    }
    return 0;
}

size_t vesicle_scatter(mpc_vesicle *v, mpc_solvent *s, unsigned char *skip, int col0, int ncols,
                       double sx)
{
    mpc_membrane *m = &v->mem;
    int size = v->comm->size, n = m->n;
    int mine = slab_meets_box(v, col0, ncols);
    if (v->meets_capacity < size) {
        v->meets = mpc_realloc(v->meets, (size_t)size * sizeof *v->meets);
        v->meets_capacity = size;
    }
    comm_allgather_int(v->comm, mine, v->meets);
    int prev = -1, next = -1, last = -1;
    for (int r = 0; r < size; r++)
        if (v->meets[r]) {
            if (r < v->rank)
                prev = r;
            if (r > v->rank && next < 0)
                next = r;
            last = r;
        }
    size_t events = 0;
    if (mine) {
        if (prev >= 0) {
            comm_recv_doubles(v->comm, m->vx, n, prev);
            comm_recv_doubles(v->comm, m->vy, n, prev);
        }
        memset(v->dp, 0, 2 * (size_t)n * sizeof(double));
        if (v->coupling == MPC_COUPLING_NORMAL) {
            mpc_couple_bounds bd = {.dt = v->dt, .lx = v->lx, .ly = v->ly, .sx = sx, .col0 = col0,
                                    .ncols = ncols};
            events = couple_scatter_normal(s, m, &v->grid, &bd, v->dp, v->dp + n, skip, &v->counts);
        } else
            events = couple_scatter(s, m, &v->grid, v->dp, v->dp + n, skip);
        int to = next >= 0 ? next : v->owner;
        if (to != v->rank) {
            comm_send_doubles(v->comm, m->vx, n, to);
            comm_send_doubles(v->comm, m->vy, n, to);
        }
    }
    if (v->rank == v->owner && last >= 0 && last != v->owner) {
        comm_recv_doubles(v->comm, m->vx, n, last);
        comm_recv_doubles(v->comm, m->vy, n, last);
    }
    v->events += (long long)events;
    return events;
}

int vesicle_inside(const mpc_vesicle *v, double x, double y)
{
    return polygon_contains(v->mem.n, v->mem.x, v->mem.y, bead_grid_image(&v->grid, x), y);
}

int vesicle_overlaps(const mpc_vesicle *v, double x, double y)
{
    return bead_grid_nearest(&v->grid, &v->mem, bead_grid_image(&v->grid, x), y, NULL) >= 0;
}

long vesicle_leaks(const mpc_vesicle *v, const mpc_solvent *s)
{
    const mpc_bead_grid *g = &v->grid;
    double x1 = g->x0 + g->nx * g->h, y1 = g->y0 + g->ny * g->h;
    long leaks = 0;
    for (size_t i = 0; i < s->n; i++) {
        double x = bead_grid_image(g, s->x[i]), y = s->y[i];
        int near = x >= g->x0 && x < x1 && y >= g->y0 && y < y1;
        /* A particle inside a bead's disk is in the membrane: it may sit on either side of the
         * line through the bead centres without having crossed. */
        if (near && bead_grid_nearest(g, &v->mem, x, y, NULL) >= 0)
            continue;
        int inside = near && polygon_contains(v->mem.n, v->mem.x, v->mem.y, x, y);
        leaks += inside != (s->species[i] == 1);
    }
    return leaks;
}
