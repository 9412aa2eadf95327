/* vesicle.c — the vesicle in a parallel run (see vesicle.h): the owner's membrane, the pick and
 * hand-off of the particles near it, the paper's scattering chain and the deferred cells. */
#include "vesicle.h"

#include <gsl/gsl_randist.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cells.h"
#include "error.h"

/* A picked particle: x, y, vx, vy, species; on the way back also its collision-skip flag. */
#define PICK_FIELDS 5
#define BACK_FIELDS 6
/* The pick allows each bead to move this many times its largest speed at the start of the step
 * times dt: the fastest bead speeds up little within a step, and a kick from a particle shows as a
 * miss in the check of docs/model.md (none in any test scene). */
#define PICK_BEAD_SPEEDS 3.0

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
    v->dtp = sc->derived.dt / sc->substeps;
    v->rv = sc->derived.rv;
    v->lx = sc->cells_x;
    v->ly = sc->walls_enabled ? sc->cells_y : 0;
    v->dt = sc->derived.dt;
    v->coupling = sc->coupling;
    v->checks = sc->derived.coupling_checks;
    v->skip_scattered = sc->derived.skip_collision;
    if (v->coupling == MPC_COUPLING_NORMAL) {
        v->back_counts = mpc_calloc((size_t)comm->size, sizeof *v->back_counts);
        solvent_init(&v->near, 0);
        double mlight = scene_lightest_mass(sc);
        v->vcap = 4 * sqrt(sc->kT / mlight) + fabs(sc->derived.wall_velocity);
        v->event_gain = 2.0 * v->checks * sc->bead_mass / mlight;
    }
    v->share = mpc_malloc(4 * (size_t)n * sizeof(double));
    if (v->coupling == MPC_COUPLING_NORMAL)
        v->bead_prev = mpc_malloc(2 * (size_t)n * sizeof(double));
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
        membrane_forces(m);
    }
    vesicle_share(v);
}

void vesicle_destroy(mpc_vesicle *v)
{
    if (v->coupling == MPC_COUPLING_NORMAL) /* first: it completes the sends from v->back */
        comm_handoff_destroy(&v->handoff);
    membrane_destroy(&v->mem);
    bead_grid_destroy(&v->grid);
    free(v->share);
    free(v->dp);
    free(v->meets);
    free(v->pick);
    free(v->gathered);
    free(v->back);
    free(v->ret);
    free(v->back_counts);
    free(v->near_skip);
    free(v->near_room);
    free(v->bead_prev);
    free(v->pick_mask);
    if (v->coupling == MPC_COUPLING_NORMAL) {
        solvent_destroy(&v->near);
        bead_grid_destroy(&v->pick_grid);
    }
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

size_t vesicle_scatter(mpc_vesicle *v, mpc_solvent *s, unsigned char *skip, int col0, int ncols)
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
        events = couple_scatter(s, m, &v->grid, v->dp, v->dp + n, skip, &v->counts.virial);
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

void vesicle_pick(mpc_vesicle *v, mpc_solvent *s)
{
    const mpc_membrane *m = &v->mem;
    double vb2 = 0, l2 = 0;
    for (int j = 0; j < m->n; j++) {
        int k = j + 1 < m->n ? j + 1 : 0;
        double dx = m->x[k] - m->x[j], dy = m->y[k] - m->y[j];
        vb2 = fmax(vb2, m->vx[j] * m->vx[j] + m->vy[j] * m->vy[j]);
        l2 = fmax(l2, dx * dx + dy * dy);
    }
    /* A point within the reach of a bond lies within reach + l/2 of one of its beads; the beads
     * move at most PICK_BEAD_SPEEDS max|v_bead| dt, the particle |v| dt. */
    const double dt = v->dt;
    const double base = COUPLE_RETURN_REACH * v->rv + 0.5 * sqrt(l2) + PICK_BEAD_SPEEDS * sqrt(vb2) * dt;
    /* Bins a particle with |vx| + |vy| <= vcap cannot reach from are skipped in O(1): most of
     * those in the box, inside the ring or beside it. */
    const double slow = base + v->vcap * dt;
    mpc_bead_grid *g = &v->pick_grid;
    bead_grid_build_margin(g, m, v->rv, slow, v->lx);
    size_t nbins = (size_t)g->nx * (size_t)g->ny;
    if (nbins > v->pick_mask_cap) {
        v->pick_mask_cap = nbins + nbins / 4;
        v->pick_mask = mpc_realloc(v->pick_mask, v->pick_mask_cap);
    }
    bead_grid_mark(g, m, slow, v->pick_mask);
    v->pick_base = base;
    v->pick_vbead = sqrt(vb2);
    v->pick_vmax = 0;
    const double ylo = g->y0, yhi = g->y0 + g->ny * g->h;
    /* The box's x-range as an offset from its left edge imaged into the lab frame: a particle
     * clearly beyond it (by more than round-off) is left without the exact imaging. */
    const double width = g->nx * g->h, bx0 = g->x0 - v->lx * floor(g->x0 / v->lx);
    const double slack = 1e-9 * v->lx, xcut = width < v->lx - 2 * slack ? width + slack : INFINITY;
    v->npick = 0;
    for (size_t i = s->n; i-- > 0;) {
        double y = s->y[i], vx = s->vx[i], vy = s->vy[i];
        if (fabs(vx) + fabs(vy) <= v->vcap) { /* >= |v| */
            if (y < ylo || y >= yhi)
                continue; /* most particles: above or below the membrane */
            double dx = s->x[i] - bx0;
            dx += dx < 0 ? v->lx : 0;
            if (dx > xcut && dx < v->lx - slack)
                continue; /* beside it */
            long b = bead_grid_bin(g, s->x[i], y);
            if (b < 0 || !v->pick_mask[b])
                continue;
        }
        double speed = sqrt(vx * vx + vy * vy); /* not hypot: a library call, and |v| is tame */
        if (!bead_grid_any_within(g, m, s->x[i], y, base + speed * dt))
            continue;
        size_t need = (v->npick + 1) * PICK_FIELDS;
        if (need > v->pick_cap) {
            v->pick_cap = 2 * need + 64 * PICK_FIELDS;
            v->pick = mpc_realloc(v->pick, v->pick_cap * sizeof *v->pick);
        }
        double *p = v->pick + v->npick * PICK_FIELDS;
        p[0] = s->x[i];
        p[1] = y;
        p[2] = vx;
        p[3] = vy;
        p[4] = s->species[i];
        v->pick_vmax = speed > v->pick_vmax ? speed : v->pick_vmax;
        v->npick++;
        solvent_remove(s, i);
    }
    v->picked += (long long)v->npick;
}

/* The squared speed a scattered particle that joins the collision stays below: each of its at most
 * K events per step may add to its m v^2 the kinetic energy of two beads (the map keeps the three's
 * energy), beads no faster than the pick assumes (PICK_BEAD_SPEEDS times the fastest at the step's
 * start). The same on every rank: vmax_all and the beads are. */
static double join_speed2(const mpc_vesicle *v)
{
    double vb = PICK_BEAD_SPEEDS * v->pick_vbead;
    return v->vmax_all * v->vmax_all + v->event_gain * vb * vb;
}

/* sum m v_x v_y of the particles of s */
static double momentum_flux_xy(const mpc_solvent *s)
{
    double f = 0;
    for (size_t i = 0; i < s->n; i++)
        f += s->mass[s->species[i]] * s->vx[i] * s->vy[i];
    return f;
}

/* The owner's part of vesicle_couple: n_sub substeps with K checks on the gathered particles
 * (v->near); returns the events, the streaming faults in *fault. */
static size_t owner_checks(mpc_vesicle *v, const mpc_geometry *geo, mpc_wall_momentum *wall,
                           mpc_stream_fault *fault)
{
    mpc_membrane *m = &v->mem;
    mpc_solvent *near = &v->near;
    const int n = m->n, K = v->checks;
    if (near->n > v->near_skip_cap) {
        v->near_skip_cap = near->n + near->n / 2 + 64;
        v->near_skip = mpc_realloc(v->near_skip, v->near_skip_cap);
        v->near_room = mpc_realloc(v->near_room, v->near_skip_cap * sizeof *v->near_room);
    }
    if (near->n) {
        memset(v->near_skip, 0, near->n);
        memset(v->near_room, 0, near->n * sizeof *v->near_room);
    }
    mpc_couple_ahead ahead = {.room = v->near_room, .wall_speed = geo->wall_speed};
    double *xp = v->bead_prev, *yp = v->bead_prev + n;
    memcpy(xp, m->x, (size_t)n * sizeof *xp);
    memcpy(yp, m->y, (size_t)n * sizeof *yp);
    memset(v->dp, 0, 2 * (size_t)n * sizeof(double));
    /* The return hop may go to any column: the particle is sent to that column's rank anyway. */
    mpc_couple_bounds bd = {.dt = v->dt, .lx = v->lx, .ly = v->ly, .sx = 0, .col0 = 0, .ncols = 0,
                            .join_speed2 = 0};
    /* the other ranks' deferred cells cover a scattered particle that joins the collision only up to
     * this speed (vesicle_defer_mask): a faster one skips it */
    if (!v->skip_scattered && v->comm->size > 1)
        bd.join_speed2 = join_speed2(v);
    size_t events = 0;
    long bad = 0;
    *fault = (mpc_stream_fault){0};
    /* their kinetic stress: the strip counted it with the velocities they started with, over the
     * whole step (stressstrip.h); they lie where its weight is 1 */
    double flux0 = momentum_flux_xy(near), flux = 0;
    const mpc_stress_strip whole = {.full = 1, .full_y = 1, .lx = v->lx, .dt = v->dt};
    for (int q = 0; q < K; q++) {
        /* substeps q n_sub / K ... (q + 1) n_sub / K: equal parts when K divides n_sub */
        int sub = (int)((long)(q + 1) * v->nsub / K - (long)q * v->nsub / K);
        flux += momentum_flux_xy(near) * sub * v->dtp;
        membrane_verlet(m, v->dtp, sub, geo, wall);
        ahead.moved = membrane_farthest_from(m, xp, yp);
        memcpy(xp, m->x, (size_t)n * sizeof *xp);
        memcpy(yp, m->y, (size_t)n * sizeof *yp);
        ahead.since = sub * v->dtp;
        mpc_stream_fault f;
        if (stream_solvent_checked(near, geo, sub * v->dtp, wall, &f, &whole, &v->near_kinetic) &&
            !bad++)
            *fault = f;
        bead_grid_follow(&v->grid, m, v->rv, COUPLE_RETURN_REACH * v->rv, v->lx);
        events += couple_scatter_normal(near, m, &v->grid, &bd, v->dp, v->dp + n, v->near_skip,
                                        v->skip_scattered, &ahead, &v->counts);
    }
    fault->count = bad;
    v->near_kinetic -= (flux - flux0 * v->dt) / v->dt;
    return events;
}

/* Appends the particles of a returned piece (BACK_FIELDS doubles each) to s and sets *skip (grown to
 * s->n) to their collision-skip flags, 0 for the particles s held before. */
static void append_returned(mpc_solvent *s, const double *p, size_t back, unsigned char **skip,
                            size_t *skip_cap)
{
    size_t n0 = s->n;
    solvent_reserve(s, n0 + back);
    for (size_t k = 0; k < back; k++) {
        const double *q = p + k * BACK_FIELDS;
        solvent_append(s, q[0], q[1], q[2], q[3], (int)q[4]);
    }
    if (s->n > *skip_cap) {
        *skip_cap = s->n + s->n / 4 + 64;
        *skip = mpc_realloc(*skip, *skip_cap);
    }
    memset(*skip, 0, n0);
    for (size_t k = 0; k < back; k++)
        (*skip)[n0 + k] = p[k * BACK_FIELDS + 5] != 0;
}

size_t vesicle_couple(mpc_vesicle *v, mpc_solvent *s, const mpc_domain *d, double sx,
                      const mpc_geometry *geo, mpc_wall_momentum *wall, unsigned char **skip,
                      size_t *skip_cap, long step)
{
    const int owner = v->rank == v->owner, size = v->comm->size;
    const size_t nb = 4 * (size_t)v->mem.n;
    if (size > 1) { /* the others' deferred cells depend on the fastest particle picked anywhere */
        v->vmax_all = v->pick_vmax;
        comm_max_double(v->comm, &v->vmax_all, 1);
    }
    size_t total = comm_gather_doubles(v->comm, v->pick, v->npick * PICK_FIELDS, v->owner,
                                       &v->gathered, &v->gathered_cap);
    v->npick = 0;
    if (!owner)
        return 0; /* the particles and beads come back in vesicle_rejoin */
    comm_handoff_complete(&v->handoff); /* the last step's pieces are out: v->back may be reused */
    mpc_solvent *near = &v->near;
    memcpy(near->mass, s->mass, sizeof near->mass);
    size_t np = total / PICK_FIELDS;
    near->n = 0;
    solvent_reserve(near, np);
    for (size_t k = 0; k < np; k++) {
        const double *p = v->gathered + k * PICK_FIELDS;
        solvent_append(near, p[0], p[1], p[2], p[3], (int)p[4]);
    }
    mpc_stream_fault fault = {0};
    char msg[600] = "";
    size_t events = owner_checks(v, geo, wall, &fault);
    if (fault.count)
        stream_fault_describe(&fault, step, msg, sizeof msg);
    /* Pack by destination: the rank that owns each particle's shifted column. Each piece starts
     * with one double, whether the owner's streaming failed, then (for the other ranks) the beads
     * x, y, vx, vy: the next step's pick needs them, and one message carries both. */
    int *dest = mpc_malloc((np ? np : 1) * sizeof *dest);
    memset(v->back_counts, 0, (size_t)size * sizeof *v->back_counts);
    for (size_t k = 0; k < np; k++) {
        dest[k] = fault.count ? v->owner : domain_owner(d, cells_column(near->x[k], sx, v->lx));
        v->back_counts[dest[k]] += BACK_FIELDS;
    }
    size_t *at = mpc_malloc((size_t)size * sizeof *at), sum = 0;
    for (int r = 0; r < size; r++) {
        size_t head = 1 + (r == v->owner ? 0 : nb);
        v->back_counts[r] += head;
        at[r] = sum + head;
        sum += v->back_counts[r];
    }
    if (sum > v->back_cap) {
        v->back_cap = sum + sum / 2 + 64 * BACK_FIELDS;
        v->back = mpc_realloc(v->back, v->back_cap * sizeof *v->back);
    }
    const mpc_membrane *m = &v->mem;
    const size_t n = (size_t)m->n;
    for (int r = 0, off = 0; r < size; off += (int)v->back_counts[r], r++) {
        double *p = v->back + off;
        p[0] = fault.count > 0;
        if (r != v->owner) {
            memcpy(p + 1, m->x, n * sizeof(double));
            memcpy(p + 1 + n, m->y, n * sizeof(double));
            memcpy(p + 1 + 2 * n, m->vx, n * sizeof(double));
            memcpy(p + 1 + 3 * n, m->vy, n * sizeof(double));
        }
    }
    const size_t mine = at[v->owner]; /* where the owner's own particles start */
    for (size_t k = 0; k < np; k++) {
        double *p = v->back + at[dest[k]];
        at[dest[k]] += BACK_FIELDS;
        p[0] = near->x[k];
        p[1] = near->y[k];
        p[2] = near->vx[k];
        p[3] = near->vy[k];
        p[4] = near->species[k];
        p[5] = v->near_skip[k];
    }
    free(at);
    free(dest);
    if (size > 1)
        comm_handoff_post(v->comm, &v->handoff, v->back, v->back_counts);
    if (fault.count)
        comm_check_all(v->comm, 1, msg); /* the others join in vesicle_rejoin, then all exit */
    append_returned(s, v->back + mine, (v->back_counts[v->owner] - 1) / BACK_FIELDS, skip,
                    skip_cap);
    v->events += (long long)events;
    return events;
}

void vesicle_rejoin(mpc_vesicle *v, mpc_solvent *s, unsigned char **skip, size_t *skip_cap)
{
    mpc_membrane *m = &v->mem;
    const size_t n = (size_t)m->n;
    if (v->rank != v->owner) {
        size_t got = comm_handoff_recv(v->comm, v->owner, &v->ret, &v->ret_cap);
        if (v->ret[0] != 0)
            comm_check_all(v->comm, 0, ""); /* the owner's streaming failed: every rank exits */
        memcpy(m->x, v->ret + 1, n * sizeof(double));
        memcpy(m->y, v->ret + 1 + n, n * sizeof(double));
        memcpy(m->vx, v->ret + 1 + 2 * n, n * sizeof(double));
        memcpy(m->vy, v->ret + 1 + 3 * n, n * sizeof(double));
        append_returned(s, v->ret + 1 + 4 * n, (got - 1 - 4 * n) / BACK_FIELDS, skip, skip_cap);
    }
    bead_grid_follow(&v->grid, m, v->rv, COUPLE_RETURN_REACH * v->rv, v->lx);
}

void vesicle_defer_mask(const mpc_vesicle *v, const mpc_cells *c, double sx, double sy,
                        double wall_speed, unsigned char *mask)
{
    memset(mask, 0, c->ncells);
    const mpc_membrane *m = &v->mem;
    /* A returned particle that joins the collision was not sent back: it started within pick_base +
     * |v| dt of a bead as it is now and flew, at most at speed |v| + 2 |u_wall| (a wall bounce gives
     * 2 u_wall - v), for dt. Where scattered particles join too, their speed is join_speed2's bound
     * (the owner makes a faster one skip). Margins for the round-off of the cell indices. */
    double speed = v->skip_scattered ? v->vmax_all : sqrt(join_speed2(v));
    double r = v->pick_base + (v->vmax_all + speed + 2 * fabs(wall_speed)) * v->dt;
    r = r * (1 + 1e-12) + 1e-9;
    const int lx = (int)c->lx, nrows = c->nrows, rowoff = 1;
    for (int j = 0; j < m->n; j++) {
        double x = m->x[j] - c->lx * floor(m->x[j] / c->lx) + sx, y = m->y[j] + sy;
        int cx0 = (int)floor(x - r), cx1 = (int)floor(x + r);
        int ry0 = (int)floor(y - r) + rowoff, ry1 = (int)floor(y + r) + rowoff;
        for (int cx = cx0; cx <= cx1; cx++) {
            int col = ((cx % lx) + lx) % lx - c->col0;
            if (col < 0 || col >= c->ncols)
                continue;
            /* rows without wrapping: a vesicle scene has walls (scene.c) */
            for (int row = ry0 < 0 ? 0 : ry0; row <= ry1 && row < nrows; row++)
                mask[(size_t)col * nrows + row] = 1;
        }
    }
}

int vesicle_inside(const mpc_vesicle *v, double x, double y)
{
    /* the grid's box holds every bead: a point outside it is outside the ring (most of them) */
    if (bead_grid_bin(&v->grid, x, y) < 0)
        return 0;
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
