#include "integrator.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef DS_BUNDLED_GSL
#include <pthread.h>
static pthread_once_t quiet_once = PTHREAD_ONCE_INIT;
static void quiet(void)
{
    gsl_set_error_handler_off();
}
void ds_gsl_quiet_once(void)
{
    pthread_once(&quiet_once, quiet);
}
#else
/* With a shared, system GSL the host owns the handler: we leave it alone
 * (documented precondition in docs/architecture.md). */
void ds_gsl_quiet_once(void) {}
#endif

/* Accepted steps one advance call may take before it gives up: a run can
 * never hang (a 600 rpm idle cycle takes about 2000). */
#define DS_INTEGRATOR_MAX_STEPS 20000000L

struct ds_integrator {
    ds_system *sys;
    const gsl_odeiv2_step_type *type;
    gsl_odeiv2_driver *driver; /* owns step, control and evolve */
    gsl_odeiv2_system gsys;
    /* One-step methods that take the start derivative and give the end one
     * (the Runge-Kutta family): driven by our own accept/reject loop, which
     * reuses the end derivative as the next start derivative and as the
     * dense output's; the multistep methods go through gsl's evolve. */
    int own_loop;
    double x;          /* the independent variable (solver/system.h) [rad] */
    double theta_hi;   /* highest crank angle reached: fixed events lie ahead of it */
    double h;          /* current step-size guess [rad] */
    double max_step;   /* [rad] */
    double fixed_step; /* [rad]; 0: adaptive (the real-time mode otherwise) */
    double *y;
    double *y_save;
    double *y_try;  /* trial state of the own loop */
    double *yerr;   /* its error estimate */
    double *g_prev; /* state-event function values at the last accepted step */
    double *jac_f0;
    double *jac_f1;
    double *jac_y;
    double *y_a;  /* state at the start of the current step */
    double *g;    /* state-event values at the end of the current step */
    double *dy_a; /* derivative at the start of the step (dense output) */
    double *dy_b; /* derivative at its end */
    double *y_s;  /* interpolated state */
    double *dy_s; /* interpolated derivative */
    double x_a;
    double x_o; /* origin of a step being re-integrated (redo_to) */
    double *y_o;
    double *dy_o;
    double sampled_to; /* samples up to this crank angle have been emitted */
    int dy_a_valid;    /* dy_a = f(x, y) of the current state */
    int dy_b_valid;    /* dy_b = f(x, y): the last step's end derivative */
    ds_sample_hook hook;
    ds_step_fn step_fn; /* ds_integrator_set_step_hook() */
    void *step_user;
    atomic_int *interrupt; /* set by another thread: return at the next step */
    long eval_limit;       /* ds_integrator_set_budget() */
    double deadline;
    long rejected; /* trials the error control rejected */
    long steps;
    long events;
};

static const struct {
    const char *name;
    const gsl_odeiv2_step_type *const *type;
} steppers[] = {
    {"rk2", &gsl_odeiv2_step_rk2},       {"rk4", &gsl_odeiv2_step_rk4},
    {"rkf45", &gsl_odeiv2_step_rkf45},   {"rkck", &gsl_odeiv2_step_rkck},
    {"rk8pd", &gsl_odeiv2_step_rk8pd},   {"msadams", &gsl_odeiv2_step_msadams},
    {"msbdf", &gsl_odeiv2_step_msbdf},   {"rk1imp", &gsl_odeiv2_step_rk1imp},
    {"rk2imp", &gsl_odeiv2_step_rk2imp}, {"rk4imp", &gsl_odeiv2_step_rk4imp},
    {"bsimp", &gsl_odeiv2_step_bsimp},
};

int ds_integrator_stepper_known(const char *name)
{
    if (name == NULL)
        return 0;
    for (size_t i = 0; i < sizeof steppers / sizeof steppers[0]; i++)
        if (strcmp(name, steppers[i].name) == 0)
            return 1;
    return 0;
}

const char *ds_integrator_stepper_list(void)
{
    return "rk2, rk4, rkf45, rkck, rk8pd, msadams, msbdf, rk1imp, rk2imp, rk4imp, bsimp";
}

static int gsl_rhs(double t, const double y[], double dydt[], void *params)
{
    ds_system *sys = params;
    int rc = ds_system_rhs(sys, t, y, dydt);
    if (rc == DS_RHS_FATAL)
        return GSL_EBADFUNC;
    if (rc != 0)
        return rc;
    if (ds_system_check_finite(sys, dydt) != 0)
        return GSL_EBADFUNC;
    return GSL_SUCCESS;
}

/* GSL is handed the integrator itself, so that the Jacobian can use its
 * scratch vectors. */
static int jac_rhs(double t, const double y[], double dydt[], void *params)
{
    ds_integrator *in = params;
    return gsl_rhs(t, y, dydt, in->sys);
}

/* Forward-difference Jacobian for the implicit steppers: n+2 evaluations,
 * each state perturbed relative to its scale. */
static int jac_fd(double t, const double y[], double *dfdy, double dfdt[], void *params)
{
    ds_integrator *in = params;
    int n = in->sys->n;
    int rc = gsl_rhs(t, y, in->jac_f0, in->sys);
    if (rc != GSL_SUCCESS)
        return rc;
    memcpy(in->jac_y, y, (size_t)n * sizeof *y);
    for (int j = 0; j < n; j++) {
        double d = 1e-7 * fmax(fabs(y[j]), in->sys->scale[j]);
        in->jac_y[j] = y[j] + d;
        rc = gsl_rhs(t, in->jac_y, in->jac_f1, in->sys);
        in->jac_y[j] = y[j];
        if (rc != GSL_SUCCESS)
            return rc;
        for (int i = 0; i < n; i++)
            dfdy[i * n + j] = (in->jac_f1[i] - in->jac_f0[i]) / d;
    }
    double dt = 1e-7;
    rc = gsl_rhs(t + dt, y, in->jac_f1, in->sys);
    if (rc != GSL_SUCCESS)
        return rc;
    for (int i = 0; i < n; i++)
        dfdt[i] = (in->jac_f1[i] - in->jac_f0[i]) / dt;
    return GSL_SUCCESS;
}

int ds_integrator_new(ds_integrator **out, ds_system *sys, const ds_integrator_settings *set,
                      ds_error *err)
{
    *out = NULL;
    const gsl_odeiv2_step_type *type = NULL;
    for (size_t i = 0; i < sizeof steppers / sizeof steppers[0]; i++)
        if (set->stepper != NULL && strcmp(set->stepper, steppers[i].name) == 0)
            type = *steppers[i].type;
    if (type == NULL)
        return ds_fail(err, DS_ERR_UNKNOWN_NAME, "stepper: unknown name \"%s\" (known: %s)",
                       set->stepper ? set->stepper : "(null)", ds_integrator_stepper_list());
    ds_gsl_quiet_once();
    ds_integrator *in = calloc(1, sizeof *in);
    size_t n = (size_t)sys->n;
    if (in == NULL)
        return ds_fail(err, DS_ERR_NOMEM, "out of memory for the integrator");
    in->sys = sys;
    in->type = type;
    in->max_step = set->max_step;
    in->fixed_step = set->fixed_step;
    in->h = set->fixed_step > 0 ? set->fixed_step : set->max_step * 0.1;
    if (set->fixed_step > 0)
        in->max_step = set->fixed_step;
    in->y = calloc(n, sizeof *in->y);
    in->y_save = calloc(n, sizeof *in->y);
    in->g_prev = calloc((size_t)sys->count + 1, sizeof *in->g_prev);
    in->jac_f0 = calloc(n, sizeof *in->y);
    in->jac_f1 = calloc(n, sizeof *in->y);
    in->jac_y = calloc(n, sizeof *in->y);
    in->y_a = calloc(n, sizeof *in->y);
    in->g = calloc((size_t)sys->count + 1, sizeof *in->g);
    in->dy_a = calloc(n, sizeof *in->y);
    in->dy_b = calloc(n, sizeof *in->y);
    in->y_s = calloc(n, sizeof *in->y);
    in->dy_s = calloc(n, sizeof *in->y);
    in->y_try = calloc(n, sizeof *in->y);
    in->y_o = calloc(n, sizeof *in->y);
    in->dy_o = calloc(n, sizeof *in->y);
    in->yerr = calloc(n, sizeof *in->y);
    in->own_loop = type->can_use_dydt_in && type->gives_exact_dydt_out &&
                   strcmp(set->stepper, "msadams") != 0 && strcmp(set->stepper, "msbdf") != 0;
    in->gsys = (gsl_odeiv2_system){jac_rhs, jac_fd, n, in};
    if (in->y && in->y_save && in->g_prev && in->jac_f0 && in->jac_f1 && in->jac_y && in->y_a &&
        in->g && in->dy_a && in->dy_b && in->y_s && in->dy_s && in->y_try && in->yerr &&
        in->y_o && in->dy_o)
        in->driver = gsl_odeiv2_driver_alloc_scaled_new(&in->gsys, type, in->h, set->abs_tol,
                                                        set->rel_tol, 1.0, 0.0, sys->scale);
    if (in->driver == NULL) {
        ds_integrator_free(in);
        return ds_fail(err, DS_ERR_NOMEM, "out of memory for the %s stepper", set->stepper);
    }
    *out = in;
    return DS_OK;
}

void ds_integrator_free(ds_integrator *in)
{
    if (in == NULL)
        return;
    if (in->driver != NULL)
        gsl_odeiv2_driver_free(in->driver);
    free(in->y);
    free(in->y_save);
    free(in->g_prev);
    free(in->jac_f0);
    free(in->jac_f1);
    free(in->jac_y);
    free(in->y_a);
    free(in->g);
    free(in->dy_a);
    free(in->dy_b);
    free(in->y_s);
    free(in->dy_s);
    free(in->y_try);
    free(in->y_o);
    free(in->dy_o);
    free(in->yerr);
    free(in);
}

double ds_integrator_theta(const ds_integrator *in)
{
    return in->y[DS_SYS_THETA];
}
double ds_integrator_x(const ds_integrator *in)
{
    return in->x;
}
double ds_integrator_theta_hi(const ds_integrator *in)
{
    return in->theta_hi;
}
const double *ds_integrator_state(const ds_integrator *in)
{
    return in->y;
}
double *ds_integrator_state_mut(ds_integrator *in)
{
    return in->y;
}
long ds_integrator_steps(const ds_integrator *in)
{
    return in->steps;
}

static void reset(ds_integrator *in)
{
    gsl_odeiv2_evolve_reset(in->driver->e);
    gsl_odeiv2_step_reset(in->driver->s);
    in->dy_a_valid = 0;
    in->dy_b_valid = 0;
}

void ds_integrator_reset(ds_integrator *in)
{
    reset(in);
}

double ds_integrator_step_guess(const ds_integrator *in)
{
    return in->h;
}

long ds_integrator_events(const ds_integrator *in)
{
    return in->events;
}

void ds_integrator_set_step_hook(ds_integrator *in, ds_step_fn fn, void *user)
{
    in->step_fn = fn;
    in->step_user = user;
}

double ds_monotonic_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void ds_integrator_set_budget(ds_integrator *in, long eval_limit, double deadline)
{
    in->eval_limit = eval_limit;
    in->deadline = deadline;
}

int ds_integrator_budget_check(const ds_system *sys, long eval_limit, double deadline,
                               double theta, double time, ds_error *err)
{
    const int evals = eval_limit > 0 && sys->rhs_evals >= eval_limit;
    if (!evals && !(deadline > 0 && ds_monotonic_seconds() >= deadline))
        return 0;
    return ds_fail(err, DS_ERR_BUDGET,
                   "the call's %s ran out at crank angle %.3f deg, time %.9g s: the state is "
                   "that of the last accepted step and the next call goes on",
                   evals ? "evaluation budget" : "time budget", theta * 180.0 / M_PI, time);
}

long ds_integrator_rejected(const ds_integrator *in)
{
    return in->rejected;
}

void ds_integrator_set_interrupt(ds_integrator *in, atomic_int *flag)
{
    in->interrupt = flag;
}

void ds_integrator_set_sample_hook(ds_integrator *in, const ds_sample_hook *hook)
{
    if (hook != NULL)
        in->hook = *hook;
    else
        memset(&in->hook, 0, sizeof in->hook);
}

static int component_fail(ds_integrator *in, int i, int rc, ds_error *err)
{
    ds_system_entry *e = &in->sys->entries[i];
    ds_error *ce = e->ops->error(e->self);
    if (ce->status != DS_OK)
        return ds_error_copy(err, ce);
    return ds_fail(err, rc, "%s: %s", e->ops->kind, ds_status_str(rc));
}

/* Evaluate every component's state-event function at (x, y). */
static void state_events(ds_integrator *in, double x, const double *y, double *g)
{
    ds_signals s;
    ds_system_signals(in->sys, x, y, &s);
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        g[i] = e->ops->state_event ? e->ops->state_event(e->self, &s, y + e->offset) : NAN;
    }
}

/* Discrete changes at the current state; @p fired is the entry whose state
 * event was located here (-1: a fixed event). */
static int handle_events(ds_integrator *in, int fired, ds_error *err)
{
    ds_signals s;
    ds_system_signals(in->sys, in->x, in->y, &s);
    s.fired = fired >= 0 ? in->sys->entries[fired].self : NULL;
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        int rc =
            e->ops->handle_event ? e->ops->handle_event(e->self, &s, in->y + e->offset) : DS_OK;
        if (rc != DS_OK)
            return component_fail(in, i, rc, err);
    }
    reset(in);
    in->events++;
    state_events(in, in->x, in->y, in->g_prev);
    return DS_OK;
}

static int map_gsl(ds_integrator *in, int status, ds_error *err)
{
    double deg = in->x * 180.0 / M_PI;
    /* A caller's callback that stopped the derivative said so in its
     * component (other statuses there may be from earlier, unrelated calls). */
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        const ds_error *ce = e->ops->error(e->self);
        if (ce->status == DS_ERR_CALLBACK)
            return ds_error_copy(err, ce);
    }
    char what[160];
    ds_system_describe_failure(in->sys, what, sizeof what);
    if (status == GSL_EBADFUNC)
        return ds_fail(
            err, DS_ERR_NONFINITE,
            "a derivative became non-finite at crank angle %.3f deg (%s; stepper %s)", deg,
            what, in->type->name);
    if (status == DS_RHS_RETRY)
        return ds_fail(err, DS_ERR_PHYSICS,
                       "%s at crank angle %.3f deg, and the step size could not be reduced "
                       "further (stepper %s)",
                       what, deg, in->type->name);
    return ds_fail(err, DS_ERR_SOLVER, "stepper %s failed at crank angle %.3f deg: %s",
                   in->type->name, deg, gsl_strerror(status));
}

static int rhs_at(ds_integrator *in, double x, const double *y, double *dy, ds_error *err)
{
    int rc = gsl_rhs(x, y, dy, in->sys);
    return rc == GSL_SUCCESS ? DS_OK : map_gsl(in, rc, err);
}

/* Smallest step before a failing step is given up [rad]. */
#define MIN_STEP 1e-12

static void swap(double **a, double **b)
{
    double *t = *a;
    *a = *b;
    *b = t;
}

/* One accepted step of a Runge-Kutta method from (x, y) toward
 * x1, with gsl's step and control objects: the start derivative is the
 * previous step's end derivative (no evaluation), the end derivative is
 * kept for the next step and the dense output.  A trial whose derivative
 * asks for a smaller step (DS_RHS_RETRY) is halved. */
static int own_step(ds_integrator *in, double x1, ds_error *err)
{
    const size_t bytes = (size_t)in->sys->n * sizeof *in->y;
    if (in->dy_b_valid) { /* the last step's end derivative starts this one */
        swap(&in->dy_a, &in->dy_b);
        in->dy_b_valid = 0;
        in->dy_a_valid = 1;
    }
    if (!in->dy_a_valid) {
        int rc = rhs_at(in, in->x, in->y, in->dy_a, err);
        if (rc != DS_OK)
            return rc;
        in->dy_a_valid = 1;
    }
    if (in->fixed_step > 0) { /* real-time mode: one attempt, no error control */
        const double h = fmin(in->fixed_step, x1 - in->x);
        memcpy(in->y_try, in->y, bytes);
        int st = gsl_odeiv2_step_apply(in->driver->s, in->x, h, in->y_try, in->yerr, in->dy_a,
                                       in->dy_b, &in->gsys);
        if (st != GSL_SUCCESS)
            return map_gsl(in, st, err);
        memcpy(in->y_a, in->y, bytes);
        in->x_a = in->x;
        swap(&in->y, &in->y_try);
        in->x = h >= x1 - in->x ? x1 : in->x + h;
        in->dy_b_valid = 1;
        return DS_OK;
    }
    const double guess = fmin(in->h, in->max_step);
    double h = guess;
    for (;;) {
        int final = 0;
        if (h >= x1 - in->x) {
            h = x1 - in->x;
            final = 1;
        }
        memcpy(in->y_try, in->y, bytes);
        int st = gsl_odeiv2_step_apply(in->driver->s, in->x, h, in->y_try, in->yerr, in->dy_a,
                                       in->dy_b, &in->gsys);
        if (st == GSL_EBADFUNC)
            return map_gsl(in, st, err);
        if (st != GSL_SUCCESS) { /* a trial stage out of range: a smaller step */
            in->rejected++;
            h *= 0.5;
            if (h < MIN_STEP)
                return map_gsl(in, st, err);
            continue;
        }
        double h_new = h;
        int adj = gsl_odeiv2_control_hadjust(in->driver->c, in->driver->s, in->y_try, in->yerr,
                                             in->dy_b, &h_new);
        if (adj == GSL_ODEIV_HADJ_DEC && h_new < h) {
            in->rejected++;
            h = h_new;
            if (h < MIN_STEP)
                return map_gsl(in, GSL_FAILURE, err);
            continue;
        }
        memcpy(in->y_a, in->y, bytes);
        in->x_a = in->x;
        swap(&in->y, &in->y_try);
        in->x = final ? x1 : in->x + h;
        in->dy_b_valid = 1;
        /* A step cut short by its end point says nothing about the step
         * the solution allows: keep the earlier guess if it was larger. */
        in->h = h_new;
        return DS_OK;
    }
}

/* One accepted step through gsl's evolve (multistep methods), the state
 * restored on failure because one gsl failure path leaves the rejected
 * state in y; the end derivative is computed when the dense output needs it. */
static int evolve_step(ds_integrator *in, double x1, ds_error *err)
{
    const size_t bytes = (size_t)in->sys->n * sizeof *in->y;
    if (!in->dy_a_valid) {
        int rc = rhs_at(in, in->x, in->y, in->dy_a, err);
        if (rc != DS_OK)
            return rc;
        in->dy_a_valid = 1;
    }
    double x_save = in->x;
    memcpy(in->y_save, in->y, bytes);
    double h = fmin(in->h, in->max_step);
    int status = gsl_odeiv2_evolve_apply(in->driver->e, in->driver->c, in->driver->s, &in->gsys,
                                         &in->x, x1, &h, in->y);
    if (status != GSL_SUCCESS) {
        in->x = x_save;
        memcpy(in->y, in->y_save, bytes);
        reset(in);
        return map_gsl(in, status, err);
    }
    if (h > 0)
        in->h = h;
    memcpy(in->y_a, in->y_save, bytes);
    in->x_a = x_save;
    int rc = rhs_at(in, in->x, in->y, in->dy_b, err);
    if (rc != DS_OK)
        return rc;
    in->dy_b_valid = 0;
    return DS_OK;
}

/* One accepted step toward x1; afterwards (x_a, y_a, dy_a) and
 * (x, y, dy_b) describe it. */
static int step_to(ds_integrator *in, double x1, ds_error *err)
{
    return in->own_loop ? own_step(in, x1, err) : evolve_step(in, x1, err);
}

/* The next step's start derivative: after a step dy_b, else dy_a. */
static void promote_end_derivative(ds_integrator *in)
{
    if (in->own_loop)
        return; /* own_step swaps when it starts */
    swap(&in->dy_a, &in->dy_b);
    in->dy_a_valid = 1;
}

/* Cubic Hermite interpolant of the last step at x: state and derivative
 * (dy NULL: not wanted). */
static void dense(const ds_integrator *in, double x, double *y, double *dy)
{
    double w[4], d[4];
    ds_hermite_weights(in->x_a, in->x, x, w, dy != NULL ? d : NULL);
    for (int i = 0; i < in->sys->n; i++) {
        y[i] = ds_hermite_sum(w, in->y_a[i], in->dy_a[i], in->y[i], in->dy_b[i]);
        if (dy != NULL)
            dy[i] = ds_hermite_sum(d, in->y_a[i], in->dy_a[i], in->y[i], in->dy_b[i]);
    }
}

void ds_integrator_set_state(ds_integrator *in, double x, const double *y, double h,
                             double theta_hi)
{
    in->x = x;
    memcpy(in->y, y, (size_t)in->sys->n * sizeof *in->y);
    in->theta_hi = theta_hi;
    in->sampled_to = in->y[DS_SYS_THETA];
    in->h = h;
    reset(in);
    state_events(in, in->x, in->y, in->g_prev);
}

int ds_integrator_start(ds_integrator *in, double theta0, ds_error *err)
{
    in->x = theta0;
    in->sampled_to = theta0;
    in->theta_hi = theta0;
    in->steps = 0;
    in->y[DS_SYS_TIME] = 0.0;
    in->y[DS_SYS_THETA] = theta0;
    ds_signals s;
    ds_system_signals(in->sys, theta0, in->y, &s);
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        ds_ok(e->ops->error(e->self)); /* a new run: no stale messages */
        int rc = e->ops->initial_state(e->self, &s, in->y + e->offset);
        if (rc != DS_OK)
            return component_fail(in, i, rc, err);
    }
    return handle_events(in, -1, err);
}

/* Illinois regula falsi: narrows the bracket [lo, hi] (f(lo) < 0 <= f(hi))
 * with the trial x, f(x), halving the retained end's value when the same
 * side moves twice; returns the next trial. */
typedef struct bracket {
    double lo, hi, f_lo, f_hi;
    int side;
} bracket;

static double illinois(bracket *b, double x, double fx)
{
    if (fx < 0) {
        b->lo = x;
        b->f_lo = fx;
        if (b->side == -1)
            b->f_hi *= 0.5;
        b->side = -1;
    } else {
        b->hi = x;
        b->f_hi = fx;
        if (b->side == 1)
            b->f_lo *= 0.5;
        b->side = 1;
    }
    double next = b->hi - b->f_hi * (b->hi - b->lo) / (b->f_hi - b->f_lo);
    return next > b->lo && next < b->hi ? next : 0.5 * (b->lo + b->hi);
}

/* Root of f(u) rising through 0 on u in [0, 1] (f(0) < 0 <= f(1)) by
 * Illinois regula falsi, to |u| 1e-13. */
typedef double (*unit_fn)(ds_integrator *in, double u, void *ctx);
static double unit_root(ds_integrator *in, unit_fn f, void *ctx, double f_lo, double f_hi)
{
    bracket b = {0.0, 1.0, f_lo, f_hi, 0};
    double um = 1.0 - f_hi / (f_hi - f_lo);
    if (!(um > 0.0 && um < 1.0))
        um = 0.5;
    for (int it = 0; it < 100 && b.hi - b.lo > 1e-13; it++) {
        double fm = f(in, um, ctx);
        if (fm == 0.0)
            return um;
        um = illinois(&b, um, fm);
    }
    return b.hi; /* the first point at or past the root */
}

/* One state (k) of the last step's interpolant at x. */
static double dense1(const ds_integrator *in, double x, int k)
{
    double w[4];
    ds_hermite_weights(in->x_a, in->x, x, w, NULL);
    return ds_hermite_sum(w, in->y_a[k], in->dy_a[k], in->y[k], in->dy_b[k]);
}

/* A level of one state on the step: state k minus level. */
typedef struct level {
    int k;
    double value;
} level;

static double level_on_step(ds_integrator *in, double u, void *ctx)
{
    const level *l = ctx;
    return dense1(in, in->x_a + u * (in->x - in->x_a), l->k) - l->value;
}

static double event_on_step(ds_integrator *in, double u, void *ctx)
{
    const int i = *(const int *)ctx;
    const double x = in->x_a + u * (in->x - in->x_a);
    dense(in, x, in->y_s, NULL);
    const ds_system_entry *e = &in->sys->entries[i];
    ds_signals s;
    ds_system_signals(in->sys, x, in->y_s, &s);
    return e->ops->state_event(e->self, &s, in->y_s + e->offset);
}

/* Where on the last step (u in [0, 1]) state k first rises to value
 * (y_a[k] < value <= y[k]). */
static double level_root(ds_integrator *in, int k, double value)
{
    level l = {k, value};
    return unit_root(in, level_on_step, &l, in->y_a[k] - value, in->y[k] - value);
}

static int emit_samples(ds_integrator *in);
static int accept(ds_integrator *in, ds_error *err);

/* Keeps the start of the last step as the origin of re-integrations. */
static void save_origin(ds_integrator *in)
{
    const size_t bytes = (size_t)in->sys->n * sizeof *in->y;
    in->x_o = in->x_a;
    memcpy(in->y_o, in->y_a, bytes);
    memcpy(in->dy_o, in->dy_a, bytes);
}

/* Re-integrate from the origin exactly to x1 (inside the step that
 * was taken from it); a step the error control cuts short on the way is
 * accepted like any other (samples, accept_step). */
static int redo_to(ds_integrator *in, double x1, ds_error *err)
{
    const size_t bytes = (size_t)in->sys->n * sizeof *in->y;
    in->x = in->x_o;
    memcpy(in->y, in->y_o, bytes);
    memcpy(in->dy_a, in->dy_o, bytes);
    if (!in->own_loop) /* a multistep method's history belongs to the undone step */
        reset(in);
    in->dy_b_valid = 0;
    in->dy_a_valid = 1;
    const double h_keep = in->h;
    int rc = DS_OK;
    while (rc == DS_OK && in->x < x1) {
        rc = step_to(in, x1, err);
        if (rc == DS_OK && in->x < x1) {
            rc = emit_samples(in);
            if (rc == DS_OK)
                rc = accept(in, err);
            promote_end_derivative(in);
        }
    }
    in->h = h_keep;
    return rc;
}

/* After a step that crossed a state event: the state-event function is
 * refined to |g| < 1e-9 by secant steps re-integrated from the start of
 * the step (the first from the interpolant's root). */
static int locate_event(ds_integrator *in, int i, double u, ds_error *err)
{
    bracket b = {in->x_a, in->x, in->g_prev[i], in->g[i], 0};
    double tm = b.lo + u * (b.hi - b.lo);
    save_origin(in);
    /* the real-time mode lands once, on the interpolant's root */
    const int iterations = in->fixed_step > 0 ? 1 : 40;
    for (int it = 0; it < iterations; it++) {
        int rc = redo_to(in, tm, err);
        if (rc != DS_OK)
            return rc;
        state_events(in, in->x, in->y, in->g);
        double gm = in->g[i];
        if (fabs(gm) < 1e-9 || b.hi - b.lo < 1e-12)
            return DS_OK;
        tm = illinois(&b, tm, gm);
    }
    return DS_OK;
}

/* Dense output for the samples the crank angle passed in this step beyond
 * the last one emitted: state and derivative from the step's interpolant,
 * no extra evaluation.  Running, the angle is x plus a constant (its
 * chord is exact); slow, a sample's x is the root of the angle's
 * interpolant. */
static int emit_samples(ds_integrator *in)
{
    if (in->hook.sample == NULL)
        return DS_OK;
    const double th_a = in->y_a[DS_SYS_THETA], th_b = in->y[DS_SYS_THETA];
    /* Samples within 1e-9 rad past the step end belong to this step. */
    const double reach = th_b + 1e-9;
    const int slow = ds_system_slow(in->sys);
    double ts = in->hook.next_sample(in->hook.user, fmax(th_a, in->sampled_to));
    in->sampled_to = fmax(in->sampled_to, th_b);
    for (; ts <= reach; ts = in->hook.next_sample(in->hook.user, ts)) {
        double xs = in->x;
        if (ts < th_b && th_b > th_a) {
            if (!slow)
                xs = in->x_a + (ts - th_a) * ((in->x - in->x_a) / (th_b - th_a));
            else if (ts > th_a)
                xs = in->x_a + level_root(in, DS_SYS_THETA, ts) * (in->x - in->x_a);
            else
                xs = in->x_a;
        }
        dense(in, fmin(xs, in->x), in->y_s, in->dy_s);
        int rc = in->hook.sample(in->hook.user, ts, in->y_s, in->dy_s);
        if (rc != DS_OK)
            return rc; /* the hook's owner has said why in err */
    }
    return DS_OK;
}

/* Outputs of the accepted state (manifold gas first, so that every
 * component's accept_step sees the same state), then each component's
 * accept_step with the step as a continuous function. */
static int accept(ds_integrator *in, ds_error *err)
{
    ds_system *sys = in->sys;
    ds_signals s;
    ds_system_signals(sys, in->x, in->y, &s);
    for (int i = 0; i < sys->count; i++) {
        ds_system_entry *e = &sys->entries[i];
        if (e->ops->prepare != NULL)
            e->ops->prepare(e->self, &s, in->y + e->offset);
    }
    for (int i = 0; i < sys->count; i++) {
        ds_system_entry *e = &sys->entries[i];
        if (e->ops->accept_step == NULL)
            continue;
        const ds_step st = {in->x_a,
                            in->x,
                            in->y_a + e->offset,
                            in->dy_a + e->offset,
                            in->y + e->offset,
                            in->dy_b + e->offset,
                            in->y_a[DS_SYS_THETA],
                            in->y[DS_SYS_THETA]};
        s.step = &st;
        int r = e->ops->accept_step(e->self, &s, in->y + e->offset);
        if (r != DS_OK)
            return component_fail(in, i, r, err);
    }
    if (in->step_fn != NULL)
        in->step_fn(in->step_user, in->x_a, in->x, in->y_a, in->dy_a, in->y, in->dy_b);
    return DS_OK;
}

/* The x at which the time reaches t_end: slow, exact (dt/dx is
 * constant); running, from dt/dtheta = 1/omega with omega's slope. */
static double x_of_time(const ds_integrator *in, double t_end)
{
    const ds_system *sys = in->sys;
    const double dt = t_end - in->y[DS_SYS_TIME];
    if (!(dt > 0))
        return in->x;
    if (ds_system_slow(sys))
        return in->x + dt * DS_SLOW_OMEGA;
    const double w = sys->omega_index > 0 ? in->y[sys->omega_index] : sys->omega;
    if (!(w > 0))
        return in->x;
    double dtheta = w * dt;
    const double *dy = in->dy_b_valid ? in->dy_b : in->dy_a_valid ? in->dy_a : NULL;
    if (dy != NULL && sys->omega_index > 0) {
        /* t(theta) = t0 + d/w - w' d^2 / (2 w^2): one Newton step */
        const double wp = dy[sys->omega_index];
        const double f = dtheta / w - wp * dtheta * dtheta / (2 * w * w) - dt;
        const double fp = 1.0 / w - wp * dtheta / (w * w);
        if (fp > 0)
            dtheta -= f / fp;
    }
    return in->x + dtheta;
}

/* The x at which the crank angle reaches theta_t: running, exact
 * (dtheta/dx = 1); slow, an estimate from the present speed (INFINITY at
 * rest or turning backward), the crossing being located after the step. */
static double x_of_angle(const ds_integrator *in, double theta_t)
{
    const double d = theta_t - in->y[DS_SYS_THETA];
    if (!ds_system_slow(in->sys))
        return in->x + d;
    const ds_system *sys = in->sys;
    const double w = sys->omega_index > 0 ? in->y[sys->omega_index] : sys->omega;
    return w > 0 ? in->x + d * (DS_SLOW_OMEGA / w) : INFINITY;
}

/* The largest step from the present state: max_step, or less where a
 * component's physics asks for it (step_limit). */
static double component_step_limit(const ds_integrator *in)
{
    const ds_system *sys = in->sys;
    double h = in->max_step;
    ds_signals s;
    int have = 0;
    for (int i = 0; i < sys->count; i++) {
        const ds_system_entry *en = &sys->entries[i];
        if (en->ops->step_limit == NULL)
            continue;
        if (!have) {
            ds_system_signals(sys, in->x, in->y, &s);
            have = 1;
        }
        const double l = en->ops->step_limit(en->self, &s, in->y + en->offset);
        if (l > 0 && l < h)
            h = l;
    }
    return h;
}

/* The next fixed event of any component after the watermark. */
static double next_fixed_event(const ds_integrator *in)
{
    const ds_system *sys = in->sys;
    double target = INFINITY;
    for (int i = 0; i < sys->count; i++) {
        const ds_system_entry *en = &sys->entries[i];
        double ev =
            en->ops->next_event ? en->ops->next_event(en->self, in->theta_hi) : INFINITY;
        if (ev < target)
            target = ev;
    }
    return target;
}

int ds_integrator_advance(ds_integrator *in, double theta_end, double t_end, ds_error *err)
{
    ds_system *sys = in->sys;
    double *g = in->g;
    int rc = DS_OK;
    int done = 0;
    int aims = 0; /* steps aimed at the time target */
    const long step_limit = in->steps + DS_INTEGRATOR_MAX_STEPS;
    /* Time targets closer than this are landed on by setting the time
     * state [s]: far below the integration error of the time. */
    const double t_snap = 1e-10;
    if (isfinite(t_end) && fabs(in->y[DS_SYS_TIME] - t_end) <= t_snap) {
        in->y[DS_SYS_TIME] = t_end;
        return DS_OK;
    }
    /* An angle within this of its target has reached it [rad]. */
    const double a_eps = 1e-12 * (1.0 + fabs(theta_end < INFINITY ? theta_end : in->theta_hi));
    if (in->y[DS_SYS_THETA] >= theta_end - a_eps)
        return DS_OK;
    while (rc == DS_OK && !done) {
        /* The next crank angle to land on: a fixed event or the end. */
        const double target = fmin(next_fixed_event(in), theta_end);
        int angle_reached = 0;
        while (rc == DS_OK && !angle_reached && !done) {
            if (in->interrupt != NULL &&
                atomic_exchange_explicit(in->interrupt, 0, memory_order_acq_rel)) {
                rc = ds_fail(err, DS_ERR_INTERRUPTED,
                             "interrupted at crank angle %.3f deg, time %.9g s: the state is "
                             "that of the last accepted step",
                             in->y[DS_SYS_THETA] * 180.0 / M_PI, in->y[DS_SYS_TIME]);
                break;
            }
            if ((in->eval_limit > 0 || in->deadline > 0) &&
                (rc = ds_integrator_budget_check(sys, in->eval_limit, in->deadline,
                                                 in->y[DS_SYS_THETA], in->y[DS_SYS_TIME],
                                                 err)) != DS_OK)
                break;
            if (in->steps >= step_limit) {
                rc = ds_fail(
                    err, DS_ERR_SOLVER,
                    "step limit of %ld steps in one call reached at crank angle %.3f deg "
                    "(stepper %s): the problem is too stiff for it",
                    (long)DS_INTEGRATOR_MAX_STEPS, in->y[DS_SYS_THETA] * 180.0 / M_PI,
                    in->type->name);
                break;
            }
            /* Aim the step at the angle target, and at the time target
             * when it is within reach; no further than any component allows. */
            double end = fmin(x_of_angle(in, target), in->x + component_step_limit(in));
            int aimed = 0;
            if (isfinite(t_end)) {
                double at = x_of_time(in, t_end);
                if (at < in->x + fmin(in->h, in->max_step) && at < end) {
                    end = fmax(at, in->x + 1e-12);
                    aimed = 1;
                }
            }
            aims += aimed;
            rc = step_to(in, end, err);
            if (rc != DS_OK)
                break;
            in->steps++;
            /* Roots inside the step, earliest first: state events (g rising
             * through zero), the time target and the angle target, each on
             * the interpolant. */
            state_events(in, in->x, in->y, g);
            double first = INFINITY;
            int fired = -1; /* state event, -2: the time target, -3: the angle */
            for (int i = 0; i < sys->count; i++)
                if (!isnan(in->g_prev[i]) && !isnan(g[i]) && in->g_prev[i] < 0 && g[i] >= 0) {
                    double u = unit_root(in, event_on_step, &i, in->g_prev[i], g[i]);
                    if (u < first) {
                        first = u;
                        fired = i;
                    }
                }
            /* The real-time mode takes at most two aimed steps: the second
             * lands within its prediction's error (far below 1e-10 s). */
            const int last_aim = in->fixed_step > 0 && aims >= 2;
            const double t_a = in->y_a[DS_SYS_TIME], t_b = in->y[DS_SYS_TIME];
            if (isfinite(t_end) && (t_b >= t_end - t_snap || last_aim)) {
                double u = t_b <= t_end + t_snap || !(t_a < t_end)
                               ? 1.0
                               : level_root(in, DS_SYS_TIME, t_end);
                if (u <= first) {
                    first = u;
                    fired = -2;
                }
            }
            const double th_a = in->y_a[DS_SYS_THETA], th_b = in->y[DS_SYS_THETA];
            if (isfinite(target) && th_b >= target - a_eps) {
                double u = th_b <= target + a_eps || !(th_a < target)
                               ? 1.0
                               : level_root(in, DS_SYS_THETA, target);
                if (u < first) {
                    first = u;
                    fired = -3;
                }
            }
            if (fired >= 0) {
                rc = locate_event(in, fired, first, err);
            } else if (fired <= -2) {
                if (first < 1.0) {
                    save_origin(in);
                    rc = redo_to(in, in->x_a + first * (in->x - in->x_a), err);
                }
                if (rc == DS_OK && fired == -2) {
                    in->y[DS_SYS_TIME] = t_end; /* within t_snap, or the interpolant's root */
                    done = 1;
                    /* an angle target met at the same point is reached too */
                    if (isfinite(target) && in->y[DS_SYS_THETA] >= target - a_eps) {
                        in->y[DS_SYS_THETA] = target;
                        angle_reached = 1;
                    }
                } else if (rc == DS_OK) {
                    in->y[DS_SYS_THETA] = target;
                    angle_reached = 1;
                }
            }
            if (rc == DS_OK)
                rc = emit_samples(in);
            in->theta_hi = fmax(in->theta_hi, in->y[DS_SYS_THETA]);
            if (rc == DS_OK)
                rc = accept(in, err);
            if (rc != DS_OK)
                break;
            if (fired >= 0) {
                rc = handle_events(in, fired, err);
                continue;
            }
            state_events(in, in->x, in->y, in->g_prev);
            if (done || angle_reached) {
                in->dy_b_valid = 0; /* a state was set */
                break;
            }
            /* At rest without a time target the angle cannot advance. */
            if (!isfinite(t_end) && th_b == th_a && in->dy_b[DS_SYS_THETA] == 0.0) {
                rc = ds_fail(err, DS_ERR_STALL,
                             "the engine is at rest at crank angle %.3f deg, t = %.9g s: an "
                             "advance by crank angle cannot end (advance by time, or turn "
                             "the starter on)",
                             th_b * 180.0 / M_PI, in->y[DS_SYS_TIME]);
                break;
            }
            promote_end_derivative(in);
        }
        if (rc == DS_OK && angle_reached) {
            rc = handle_events(in, -1, err);
            if (target >= theta_end - a_eps)
                done = 1;
        }
    }
    return rc;
}
