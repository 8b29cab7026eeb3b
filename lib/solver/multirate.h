/* Each cylinder on its own steps (multirate): an engine whose cylinders
 * meet only through the crankshaft (prescribed manifolds, no air path) is
 * advanced in macro steps of crank angle.  In each, every cylinder is
 * integrated alone by its own integrator (its GSL step, control and
 * error estimate) under a predicted speed omega(theta); then the
 * crankshaft and governor (the core) are integrated with the cylinders'
 * torques taken from their trajectories; if the core's speed leaves the
 * prediction by more than the coupling tolerance, the macro step is
 * repeated with the core's speed as the prediction (docs/architecture.md,
 * "Each cylinder on its own steps").  Where it does not apply (near zero
 * speed, before the speed history covers one firing period, or when the
 * corrector does not settle) the engine's coupled integrator takes the
 * step.  The whole state stays in the coupled integrator between macro
 * steps. */
#ifndef DS_SOLVER_MULTIRATE_H
#define DS_SOLVER_MULTIRATE_H

#include "components/crankshaft.h"
#include "components/cylinder.h"
#include "integrator.h"

#include <stdatomic.h>

typedef struct ds_multirate ds_multirate;

/* Cylinders a multirate driver takes (the engine's own limit). */
#define DS_MULTIRATE_MAX_CYLINDERS 64

typedef struct ds_multirate_config {
    ds_system *sys;         /* the engine's system: ncyl cylinders first, the crankshaft last */
    ds_integrator *coupled; /* its integrator, which holds the state */
    ds_integrator_settings set;
    int ncyl;
    ds_cylinder **cyl;
    ds_crankshaft *cs;
    double period;         /* the speed's period in crank angle [rad] */
    ds_sample_hook hook;   /* the engine's samples */
    atomic_int *interrupt; /* ds_engine_interrupt()'s flag, read before each macro step */
} ds_multirate_config;

/* DS_OK, or DS_ERR_NOMEM with err set. */
int ds_multirate_new(ds_multirate **out, const ds_multirate_config *cfg, ds_error *err);
void ds_multirate_free(ds_multirate *mr);

/* As ds_integrator_advance() on the coupled integrator. */
int ds_multirate_advance(ds_multirate *mr, double theta_end, double t_end, ds_error *err);

/* The call's budget: before each macro step, DS_ERR_BUDGET once the
 * whole-engine evaluations (the coupled integrator's and the multirate
 * equivalents) reach eval_limit (0: none) or the monotonic clock reaches
 * deadline [s] (0: none). */
void ds_multirate_set_budget(ds_multirate *mr, double eval_limit, double deadline);

/* Drops every sub-integrator's stepper history (inputs changed between calls). */
void ds_multirate_reset(ds_multirate *mr);

/* Work done since the start: derivative evaluations in whole-system
 * equivalents (each cylinder's and the core's evaluations count 1/ncyl),
 * accepted core steps, macro steps, repeated macro steps and macro steps
 * the coupled integrator took instead. */
typedef struct ds_multirate_stats {
    double evals;
    long steps, events, macro, repeated, coupled, rejected;
} ds_multirate_stats;
void ds_multirate_get_stats(const ds_multirate *mr, ds_multirate_stats *st);

/* The sub-integrators' step guesses, as plain memory for snapshots. */
void ds_multirate_data(ds_multirate *mr, void **ptr, size_t *size);

#endif
