/* Drives a ds_system with a GSL stepper over its independent variable x
 * (solver/system.h): steps to each fixed crank-angle event and time
 * target, resets the stepper after every discrete change, locates state
 * events (ignition, the speed's mode changes) on the interpolant and by
 * re-integration, and restores the last good state on any failure.  GSL
 * stays behind this interface. */
#ifndef DS_SOLVER_INTEGRATOR_H
#define DS_SOLVER_INTEGRATOR_H

#include "system.h"

#include <stdatomic.h>

typedef struct ds_integrator ds_integrator;

typedef struct ds_integrator_settings {
    const char *stepper; /* GSL name, see ds_integrator_stepper_known() */
    double rel_tol;
    double abs_tol;    /* relative to each state's scale */
    double max_step;   /* [rad] */
    double fixed_step; /* [rad]; 0: adaptive */
} ds_integrator_settings;

/* Validates public run options (dieselsim/cylinder.h) of any supported
 * size into a full copy @p out (defaults for fields an older caller does
 * not know) and the settings; the message names the field. */
struct ds_run_options;
int ds_run_options_check(ds_error *e, const struct ds_run_options *in,
                         struct ds_run_options *out, ds_integrator_settings *set);

/* 1 if name is a stepper this library offers. */
int ds_integrator_stepper_known(const char *name);
/* Comma-separated list of the names, for messages. */
const char *ds_integrator_stepper_list(void);

/* Creates an integrator for a finalized system; on failure err says why. */
int ds_integrator_new(ds_integrator **out, ds_system *sys, const ds_integrator_settings *set,
                      ds_error *err);
void ds_integrator_free(ds_integrator *in);

/* Sets x and the crank angle to theta0 and asks every component for its
 * initial state. */
int ds_integrator_start(ds_integrator *in, double theta0, ds_error *err);

/* Integrates until the crank angle reaches theta_end (INFINITY: no angle
 * limit), or the time reaches t_end (INFINITY: no time limit), whichever
 * comes first, handling events.  At rest without a time limit it returns
 * DS_ERR_STALL.  On failure the state of the last good step is kept and
 * err says what happened. */
int ds_integrator_advance(ds_integrator *in, double theta_end, double t_end, ds_error *err);

/* Dense output: next_sample(user, theta) gives the next sample crank angle
 * strictly after theta (or INFINITY); sample(user, theta, y, dy) is called
 * at each, the first time the crank angle passes it, with the state and its
 * derivative (d/dx) interpolated by cubic Hermite within the step (no
 * evaluation of the system).  A nonzero return from sample stops the run
 * with that status. */
typedef struct ds_sample_hook {
    double (*next_sample)(void *user, double theta);
    int (*sample)(void *user, double theta, const double *y, const double *dy);
    void *user;
} ds_sample_hook;
void ds_integrator_set_sample_hook(ds_integrator *in, const ds_sample_hook *hook);

/* Called after every accepted step with the whole step (n states at both
 * ends with their derivatives d/dx): the multirate driver records the
 * trajectories with it.  NULL fn: none. */
typedef void (*ds_step_fn)(void *user, double x_a, double x_b, const double *y_a,
                           const double *dy_a, const double *y_b, const double *dy_b);
void ds_integrator_set_step_hook(ds_integrator *in, ds_step_fn fn, void *user);

/* A budget for the calls that follow: ds_integrator_advance() returns
 * DS_ERR_BUDGET before a step once the system's evaluation count reaches
 * eval_limit (0: none) or the monotonic clock reaches deadline [s] (0:
 * none). */
void ds_integrator_set_budget(ds_integrator *in, long eval_limit, double deadline);
/* 0, or DS_ERR_BUDGET with err set, for the present state of a budget. */
int ds_integrator_budget_check(const ds_system *sys, long eval_limit, double deadline,
                               double theta, double time, ds_error *err);
/* The monotonic clock [s]. */
double ds_monotonic_seconds(void);
/* Trial steps the error control rejected since the start. */
long ds_integrator_rejected(const ds_integrator *in);

/* A flag another thread may set: ds_integrator_advance() clears it and
 * returns DS_ERR_INTERRUPTED before its next step (NULL: none). */
void ds_integrator_set_interrupt(ds_integrator *in, atomic_int *flag);

/* The step-size guess [rad] for the next step, and setting the whole
 * integration state at once (snapshot restore): x, y (copied), h and the
 * crank-angle watermark; the stepper is reset and the state-event values
 * recomputed. */
double ds_integrator_step_guess(const ds_integrator *in);
void ds_integrator_set_state(ds_integrator *in, double x, const double *y, double h,
                             double theta_hi);

/* Discards stepper history (after the caller changed inputs between calls). */
void ds_integrator_reset(ds_integrator *in);
long ds_integrator_events(const ds_integrator *in);

/* The crank angle (state 1), the independent variable x, and the highest
 * crank angle reached (the events' watermark) [rad]. */
double ds_integrator_theta(const ds_integrator *in);
double ds_integrator_x(const ds_integrator *in);
double ds_integrator_theta_hi(const ds_integrator *in);
const double *ds_integrator_state(const ds_integrator *in);
double *ds_integrator_state_mut(ds_integrator *in);
long ds_integrator_steps(const ds_integrator *in);

/* Make sure the private GSL copy never calls abort() (once per process;
 * touches only the bundled copy, see docs/architecture.md). */
void ds_gsl_quiet_once(void);

#endif
