/* solvent.h — the solvent particles a rank holds, as plain structure-of-arrays.
 *
 * Positions are unshifted lab coordinates, x in [0, L_x), y in [0, L_y]. Each particle carries a
 * species index; masses live in a per-species table so that the inner fluid of a vesicle (another
 * mass) needs no extra per-particle array. Arrays grow geometrically and are never shrunk.
 *
 * A second set of arrays of the same capacity (the "spare" one) lets the binning reorder the particles
 * into cell order out of place: it writes the spare arrays and then swaps the two sets.
 */
#ifndef MPC_SOLVENT_H
#define MPC_SOLVENT_H

#include <stddef.h>

#define MPC_MAX_SPECIES 2

/* The most particles the program handles in one run (and so on one rank): domain.c sends particle
 * counts as int MPI counts and cells.c indexes cells with int, so the scene validation refuses more
 * (scene.c), and a count beyond it (a corrupt checkpoint) is refused by solvent_try_reserve. */
#define MPC_MAX_PARTICLES 2147483647LL

typedef struct {
    size_t n, capacity;
    double *x, *y, *vx, *vy;
    unsigned char *species;
    double *x2, *y2, *vx2, *vy2; /* spare arrays, contents meaningless between calls */
    unsigned char *species2;
    double mass[MPC_MAX_SPECIES]; /* mass of each species, in m_out */
} mpc_solvent;

void solvent_init(mpc_solvent *s, size_t capacity);
void solvent_destroy(mpc_solvent *s);
/* Makes room for at least n particles (contents kept). Dies with one line if n exceeds
 * MPC_MAX_PARTICLES (a bug or a corrupt count: callers with untrusted counts use the next one). */
void solvent_reserve(mpc_solvent *s, size_t n);
/* The same, but returns -1 (nothing changed) if n exceeds MPC_MAX_PARTICLES or memory runs out;
 * 0 on success. For counts read from a file. */
int solvent_try_reserve(mpc_solvent *s, size_t n);
void solvent_append(mpc_solvent *s, double x, double y, double vx, double vy, int species);
/* Makes the spare arrays the particle arrays and the other way round. */
void solvent_swap_spare(mpc_solvent *s);
/* Removes particle i by moving the last particle into its slot (order is not kept). */
void solvent_remove(mpc_solvent *s, size_t i);
/* The kinetic energy sum of m v^2 / 2 of the particles held. */
double solvent_kinetic_energy(const mpc_solvent *s);

#endif
