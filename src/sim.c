/* sim.c — the driver of one run (see sim.h): it builds the stages a scene needs and runs them.
 * The physics lives in the kernels, the observables in sample.c and observables.c, what is printed
 * in report.c, signals and checkpoints in control.c. */
#include "sim.h"

#include <gsl/gsl_rng.h>
#include <string.h>

#include "error.h"
#include "memory.h"
#include "h5io.h"
#include "sim_internal.h"
#include "xdmf.h"

/* One value of parameters/derived. */
static void write_derived(void *out, const char *name, double value, int integer, int is_bool)
{
    if (integer)
        h5md_derived_int(out, name, (long long)value, is_bool);
    else
        h5md_derived(out, name, value);
}

static void open_output(mpc_sim *s, const char *scene_text, int nover, char *const *over,
                        int append)
{
    const mpc_scene *sc = &s->sc;
    s->have_output = strcmp(sc->output, "none") != 0;
    if (!s->have_output)
        return;
    int failed = 0;
    if (s->rank == 0)
        failed = append ? h5md_open_append(&s->out, sc->output, s->step / sc->sample_every, sc) != 0
                        : h5md_create(&s->out, sc->output, sc, scene_text, nover, over) != 0;
    if (s->rank == 0 && !append && !failed) /* a restart checks that its output carries it */
        h5io_attr_string(s->out.parameters, "run_id", s->run_id);
    comm_bcast(&s->comm, &failed, sizeof failed, 0);
    /* a missing or unreadable output of a restart is refused before (control_check_output_run) */
    if (failed)
        comm_fail_all(&s->comm,
                      append ? "%s: [run] output = %s cannot be reopened to continue: HDF5 cannot open "
                               "it for writing (check its permissions); a restart appends to the "
                               "output of the run that wrote the checkpoint (-o PATH)"
                             : "%s: [run] output = %s cannot be created; check that its directory "
                               "exists and is writable, or pass -o PATH",
                      sc->path, sc->output);
    if (s->rank)
        return;
    h5md_derived_int(&s->out, "ranks", s->size, 0);
    h5md_derived_int(&s->out, "particles", s->n_start, 0);
    scene_visit_derived(sc, write_derived, &s->out);
    obs_open_output(&s->obs, &s->out);
}

int sim_stages(const mpc_scene *sc, int ranks, int *ids)
{
    int n = 0;
    /* The paper's coupling: membrane, beads to every rank, then the scattering chain. The normal
     * coupling runs the membrane inside the couple stage (checks between its substeps) and hands
     * the beads on after it. */
    const int paper = sc->has_vesicle && sc->coupling == MPC_COUPLING_PAPER;
    if (paper) {
        ids[n++] = TIMER_MEMBRANE;
        ids[n++] = TIMER_HANDOFF;
    }
    ids[n++] = TIMER_STREAM;
    ids[n++] = TIMER_MIGRATE;
    if (sc->has_vesicle)
        ids[n++] = TIMER_COUPLE;
    ids[n++] = TIMER_BIN;
    ids[n++] = TIMER_COLLIDE;
    if (sc->has_vesicle && !paper) {
        /* the other ranks collide the cells far from the membrane while the owner works, then
         * take the beads and the returned particles and collide the rest (no other rank: no near
         * stage) */
        ids[n++] = TIMER_HANDOFF;
        if (ranks > 1)
            ids[n++] = TIMER_NEAR;
    }
    ids[n++] = TIMER_OBSERVE;
    if (sc->fields_every > 0 && strcmp(sc->output, "none"))
        ids[n++] = TIMER_FIELDS;
    ids[n++] = TIMER_OUTPUT;
    if (strcmp(sc->checkpoint, "none"))
        ids[n++] = TIMER_CHECKPOINT; /* run by sim_run between steps */
    return n;
}

mpc_sim *sim_create(const mpc_comm *comm, const mpc_scene *sc, const char *scene_text,
                    int noverrides, char *const *overrides, int verbose, const char *restart)
{
    mpc_sim *s = mpc_calloc(1, sizeof *s);
    s->sc = *sc;
    s->comm = *comm;
    s->rank = comm->rank;
    s->size = comm->size;
    s->verbose = verbose;
    s->noverrides = noverrides;
    s->overrides = overrides;
    s->wall_start = comm_time();
    s->targets_checked_at = -1;

    /* the memory first, before anything is allocated or any file touched: the ranks sharing a
     * node share its memory (a node with the most ranks decides) */
    char err[MPC_SCENE_ERRLEN];
    int here = comm_ranks_on_node(comm), phys_fail;
    phys_fail = memory_check(sc, s->size, here, memory_physical(), err, sizeof err) != 0;
    if (comm_any(comm, phys_fail)) {
        int speaker = phys_fail ? s->size - s->rank : 0; /* the lowest failing rank's figures */
        comm_max_int(comm, &speaker, 1);
        comm_bcast(comm, err, sizeof err, s->size - speaker);
        comm_fail_all(comm, "%s: %s", sc->path, err);
    }
    control_preflight(s, restart);

    s->geo = (mpc_geometry){.lx = sc->cells_x, .ly = sc->cells_y, .walls = sc->walls_enabled,
                            .wall_speed = sc->derived.wall_velocity, .body_force = sc->body_force};
    if (domain_init(&s->dom, &s->comm, sc->cells_x, setup_max_columns_per_step(sc),
                    setup_owner_load(sc), err, sizeof err))
        comm_fail_all(&s->comm, "%s: %s", sc->path, err);
    cells_init(&s->cells, &s->geo, s->dom.col0, s->dom.ncols);
    rng_init(&s->rng, (unsigned long)sc->seed, s->rank);
    s->rule = collide_rule(sc);
    if (sc->has_vesicle)
        vesicle_init(&s->ves, sc, &s->comm, s->rng.local, setup_steady_flow);
    sample_init(s);
    if (obs_targets_parse(&s->obs, sc->target_error, err, sizeof err))
        comm_fail_all(&s->comm, "%s: %s", sc->path, err);
    setup_fill_solvent(s);

    s->n_start = comm_sum_ll(&s->comm, (long long)s->sol.n);
    setup_total_momentum(s, s->p_start);
    comm_sum_double(&s->comm, s->p_start, 2);
    /* the body force acts on the solvent only (and is refused with a vesicle) */
    for (size_t i = 0; i < s->sol.n; i++)
        s->total_mass += s->sol.mass[s->sol.species[i]];
    comm_sum_double(&s->comm, &s->total_mass, 1);

    s->have_fields = sc->fields_every > 0 && strcmp(sc->output, "none") != 0;
    if (s->have_fields) {
        fields_path(sc->output, s->fields_file, sizeof s->fields_file);
        if (!restart) /* a restart reopens it for appending, in control_restart */
            fields_open(&s->fields, &s->comm, sc, &s->dom, s->fields_file, -1);
    }
    s->nstages = sim_stages(sc, s->size, s->stages);
    skipcells_init(&s->skipcells,
                   sc->has_vesicle && sc->coupling == MPC_COUPLING_NORMAL && s->rank != s->ves.owner,
                   s->cells.ncells);
    if (restart)
        control_restart(s, restart);
    if (sc->has_vesicle) /* the first step's stress strip, from the beads it starts from */
        sample_place_strip(s);
    open_output(s, scene_text, noverrides, overrides, restart != NULL);
    if (verbose >= 2 && s->rank == 0)
        report_banner(s);
    return s;
}

/* A particle the kernel cannot stream (non-finite, absurdly fast, outside the box) stops every
 * rank with one line naming it and the step, before it can corrupt the migration or the cells. */
static void stage_stream(mpc_sim *s)
{
    /* the normal coupling streams the particles near the membrane on its owner */
    if (s->sc.has_vesicle && s->sc.coupling == MPC_COUPLING_NORMAL)
        vesicle_pick(&s->ves, &s->sol);
    mpc_stream_fault fault;
    long bad = stream_solvent_checked(&s->sol, &s->geo, s->sc.derived.dt, &s->win.dp, &fault,
                                      s->sc.has_vesicle ? &s->strip : NULL,
                                      &s->win.strip[STRIP_CORRECTIONS]);
    char msg[600] = "";
    if (bad)
        stream_fault_describe(&fault, s->step, msg, sizeof msg);
    comm_check_all(&s->comm, bad > 0, msg);
}

static void stage_couple(mpc_sim *s)
{
    if (s->sc.coupling == MPC_COUPLING_NORMAL) {
        mpc_skipcells *k = &s->skipcells;
        vesicle_couple(&s->ves, &s->sol, &s->dom, s->shift[0], &s->geo, &s->win.dp, &k->skip,
                       &k->capacity, s->step);
        /* the flags say who skips (those sent back, and the scattered where vesicle.skip_collision
         * asks); the other ranks hold no returned particle yet */
        k->now = !k->deferring ? k->skip : NULL;
        return;
    }
    /* After migration: the same physics as before it (positions are unshifted), and the skip
     * flags then need not travel with the particles. */
    unsigned char *skip = skipcells_clear(&s->skipcells, s->sol.n);
    vesicle_scatter(&s->ves, &s->sol, skip, s->dom.col0, s->dom.ncols);
    s->skipcells.now = s->sc.derived.skip_collision ? skip : NULL;
}

static void stage_fields(mpc_sim *s)
{
    const mpc_scene *sc = &s->sc;
    if (s->step % sc->profile_every == 0)
        fields_accumulate(&s->fields, &s->sol);
    if (s->step % sc->fields_every)
        return;
    const double *x = sc->has_vesicle ? s->ves.mem.x : NULL, *y = sc->has_vesicle ? s->ves.mem.y : NULL;
    fields_write(&s->fields, s->step, s->step * sc->derived.dt, x, y);
    if (s->rank == 0)
        xdmf_write(sc, s->fields_file, (long)s->fields.rows, s->fields.nfields);
}

static void stage_output(mpc_sim *s)
{
    if (s->step % s->sc.sample_every || s->rank)
        return;
    double now = comm_time();
    if (now < s->next_progress)
        return;
    if (s->have_output)
        h5md_flush(&s->out);
    if (s->verbose >= 2)
        report_progress(s, now);
    s->next_progress = now + s->sc.progress_interval;
}

/* The collision of the binned cells; on profile steps it also sums the temperature profile. */
static void collide_binned(mpc_sim *s)
{
    collide_solvent(&s->sol, &s->cells, &s->geo, &s->rule, s->rng.local, &s->scratch, &s->win.dp,
                    s->step % s->sc.profile_every == 0 ? &s->win.tsum : NULL,
                    s->sc.has_vesicle ? &s->strip : NULL, s->win.strip);
}

static void stage_membrane(mpc_sim *s) { vesicle_md(&s->ves, &s->geo, &s->win.dp); }

/* The beads to every rank; with the normal coupling also the particles the owner streamed. */
static void stage_handoff(mpc_sim *s)
{
    if (s->sc.coupling == MPC_COUPLING_NORMAL)
        vesicle_rejoin(&s->ves, &s->sol, &s->skipcells.skip, &s->skipcells.capacity);
    else
        vesicle_share(&s->ves);
}

/* The random grid shift (the same on every rank) and the particles to the owners of their
 * shifted columns. */
static void stage_migrate(mpc_sim *s)
{
    s->shift[0] = s->shift[1] = 0;
    if (s->sc.grid_shift) {
        s->shift[0] = gsl_rng_uniform(s->rng.shared) - 0.5;
        s->shift[1] = gsl_rng_uniform(s->rng.shared) - 0.5;
    }
    domain_migrate(&s->dom, &s->sol, s->shift[0], s->sc.cells_x);
}

/* The counting sort into the shifted cells; with the deferred collision (normal coupling, ranks
 * other than the owner) the cells near the membrane are left for the near stage. */
static void stage_bin(mpc_sim *s)
{
    size_t outside = skipcells_bin(&s->skipcells, &s->ves, &s->cells, &s->sol, &s->geo, s->shift[0],
                                   s->shift[1], s->sc.derived.wall_velocity);
    if (outside)
        MPC_DIE("%zu particles outside this rank's cells after migration (a bug)", outside);
}

/* The deferred cells, once the owner's particles are back: binned and collided. */
static void stage_near(mpc_sim *s)
{
    if (!s->skipcells.deferring)
        return;
    size_t misplaced;
    size_t outside = skipcells_bin_rest(&s->skipcells, &s->cells, &s->sol, &s->geo, &misplaced);
    if (outside || misplaced)
        MPC_DIE("%zu returned particles outside this rank's cells, %zu in cells already collided "
                "(a bug)", outside, misplaced);
    collide_binned(s);
}

static void stage_observe(mpc_sim *s)
{
    sample_every_step(s);
    if (s->step % s->sc.profile_every == 0)
        sample_accumulate(s);
    if (s->step % s->sc.sample_every == 0)
        sample_take(s);
}

/* Each stage's work, by its timer (the checkpoint is written between steps, see sim_run). */
static void (*const STAGE[TIMER_COUNT])(mpc_sim *) = {
    [TIMER_MEMBRANE] = stage_membrane, [TIMER_HANDOFF] = stage_handoff,
    [TIMER_STREAM] = stage_stream,     [TIMER_MIGRATE] = stage_migrate,
    [TIMER_COUPLE] = stage_couple,     [TIMER_BIN] = stage_bin,
    [TIMER_NEAR] = stage_near,         [TIMER_COLLIDE] = collide_binned,
    [TIMER_OBSERVE] = stage_observe,   [TIMER_FIELDS] = stage_fields,
    [TIMER_OUTPUT] = stage_output,
};

static void step(mpc_sim *s)
{
    s->step++; /* the stages see the number of the step they compute */
    s->skipcells.now = NULL;
    for (int k = 0; k < s->nstages; k++) {
        mpc_timer_id id = (mpc_timer_id)s->stages[k];
        timer_start(&s->timers, id);
        if (STAGE[id])
            STAGE[id](s);
        timer_stop(&s->timers, id);
    }
}

/* Collective (every STOP_CHECK steps): has a rank been signalled, or is the time limit near? */
#define STOP_CHECK 10

void sim_run(mpc_sim *s, mpc_run_record *res)
{
    const mpc_scene *sc = &s->sc;
    s->t0 = comm_time();
    s->next_progress = s->t0 + sc->progress_interval;
    s->start_step = s->step;
    int stopped = 0, why = 0;
    while (s->step < sc->steps) {
        step(s);
        if (sc->checkpoint_every && s->step % sc->checkpoint_every == 0 && s->step < sc->steps)
            control_checkpoint(s, sc->steps);
        if (s->step % STOP_CHECK == 0 && s->step < sc->steps && control_must_stop(s, &why)) {
            stopped = 1;
            break;
        }
    }
    /* a run that met its run.target_error has ended: only a signal or run.max_hours leave it to
     * --restart */
    control_checkpoint(s, stopped && why != CONTROL_TARGETS_MET ? sc->steps : s->step);
    if (stopped && s->rank == 0 && s->verbose)
        control_report_stop(s, why);
    sample_summarize(s, res, comm_time() - s->t0);
    res->stopped = stopped;
    res->step = s->step;
    res->updates = (double)s->n_start * (double)(s->step - s->start_step);
    if (s->rank == 0 && s->have_output)
        h5md_flush(&s->out);
    if (s->verbose && s->rank == 0)
        report_summary(s, res);
    timers_average(&s->timers, &s->comm, res->stage_seconds);
    if (s->verbose)
        timers_report(&s->timers, &s->comm, s->stages, s->nstages, res->updates, stdout);
}

mpc_obs_stat sim_stat(const mpc_sim *s, mpc_obs_id id, int k) { return obs_stat(&s->obs, id, k); }

const double *sim_profile(const mpc_sim *s) { return s->profile_mean; }

int sim_mode_spectrum(const mpc_sim *s, double *radius, const double **mean, const double **err)
{
    if (!s->sc.has_vesicle)
        return -1;
    *radius = s->radius_mean;
    *mean = s->mode_mean;
    *err = s->mode_err;
    return s->mw.nmodes;
}

void sim_destroy(mpc_sim **sp)
{
    mpc_sim *s = *sp;
    if (!s)
        return;
    if (s->rank == 0) /* the disk reserve first: the close's flush may need its room */
        control_release_locks();
    if (s->rank == 0 && s->have_output)
        h5md_close(&s->out);
    if (s->have_fields)
        fields_close(&s->fields);
    sample_destroy(s);
    if (s->sc.has_vesicle)
        vesicle_destroy(&s->ves);
    skipcells_destroy(&s->skipcells);
    domain_destroy(&s->dom);
    solvent_destroy(&s->sol);
    cells_destroy(&s->cells);
    rng_destroy(&s->rng);
    cell_scratch_destroy(&s->scratch);
    free(s);
    *sp = NULL;
}
