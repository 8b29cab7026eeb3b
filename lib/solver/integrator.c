#include "integrator.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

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
    double theta;
    double h;        /* current step-size guess [rad] */
    double max_step; /* [rad] */
    double *y;
    double *y_save;
    double *g_prev; /* state-event function values at the last accepted step */
    double *jac_f0;
    double *jac_f1;
    double *jac_y;
    double *y_a;  /* state at the start of the current step */
    double *g;    /* state-event values at the end of the current step */
    double *dy_a; /* derivative at the start of the step (dense output) */
    double *dy_b; /* derivative at its end */
    double *y_s;  /* interpolated state */
    int dy_a_valid;
    ds_sample_hook hook;
    atomic_int *interrupt; /* set by another thread: return at the next step */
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
    for (int i = 0; i < sys->n; i++)
        if (!isfinite(dydt[i])) {
            sys->fail_entry = -1; /* state 0 is the time */
            for (int k = 0; k < sys->count; k++)
                if (i >= sys->entries[k].offset &&
                    i < sys->entries[k].offset + sys->entries[k].size)
                    sys->fail_entry = k;
            sys->range = (ds_range_report){"the derivative of a state", "", dydt[i], 0, 0};
            return GSL_EBADFUNC;
        }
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
    in->h = set->max_step * 0.1;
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
    in->gsys = (gsl_odeiv2_system){jac_rhs, jac_fd, n, in};
    if (in->y && in->y_save && in->g_prev && in->jac_f0 && in->jac_f1 && in->jac_y && in->y_a &&
        in->g && in->dy_a && in->dy_b && in->y_s)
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
    free(in);
}

double ds_integrator_theta(const ds_integrator *in)
{
    return in->theta;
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

/* Evaluate every component's state-event function at (theta, y). */
static void state_events(ds_integrator *in, double theta, const double *y, double *g)
{
    ds_signals s;
    ds_system_signals(in->sys, theta, y, &s);
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        g[i] = e->ops->state_event ? e->ops->state_event(e->self, &s, y + e->offset) : NAN;
    }
}

static int handle_events(ds_integrator *in, ds_error *err)
{
    ds_signals s;
    ds_system_signals(in->sys, in->theta, in->y, &s);
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        int rc =
            e->ops->handle_event ? e->ops->handle_event(e->self, &s, in->y + e->offset) : DS_OK;
        if (rc != DS_OK)
            return component_fail(in, i, rc, err);
    }
    reset(in);
    in->events++;
    state_events(in, in->theta, in->y, in->g_prev);
    return DS_OK;
}

static int map_gsl(ds_integrator *in, int status, ds_error *err)
{
    double deg = in->theta * 180.0 / M_PI;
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

/* One evolve step toward t1 with the saved state restored on failure. */
static int step_to(ds_integrator *in, double t1, ds_error *err)
{
    int n = in->sys->n;
    double theta_save = in->theta;
    memcpy(in->y_save, in->y, (size_t)n * sizeof *in->y);
    double h = fmin(in->h, in->max_step);
    int status = gsl_odeiv2_evolve_apply(in->driver->e, in->driver->c, in->driver->s, &in->gsys,
                                         &in->theta, t1, &h, in->y);
    if (status != GSL_SUCCESS) {
        in->theta = theta_save;
        memcpy(in->y, in->y_save, (size_t)n * sizeof *in->y);
        reset(in);
        return map_gsl(in, status, err);
    }
    if (h > 0)
        in->h = h;
    return DS_OK;
}

/* Integrate from the saved state exactly to t1 (restores first). */
static int redo_to(ds_integrator *in, double theta0, const double *y0, double t1, ds_error *err)
{
    int n = in->sys->n;
    in->theta = theta0;
    memcpy(in->y, y0, (size_t)n * sizeof *in->y);
    reset(in);
    while (in->theta < t1) {
        int rc = step_to(in, fmin(t1, in->theta + in->max_step), err);
        if (rc != DS_OK)
            return rc;
    }
    return DS_OK;
}

void ds_integrator_set_state(ds_integrator *in, double theta, const double *y, double h)
{
    in->theta = theta;
    memcpy(in->y, y, (size_t)in->sys->n * sizeof *in->y);
    in->h = h;
    reset(in);
    state_events(in, in->theta, in->y, in->g_prev);
}

int ds_integrator_start(ds_integrator *in, double theta0, ds_error *err)
{
    in->theta = theta0;
    in->steps = 0;
    in->y[0] = 0.0;
    ds_signals s;
    ds_system_signals(in->sys, theta0, in->y, &s);
    for (int i = 0; i < in->sys->count; i++) {
        ds_system_entry *e = &in->sys->entries[i];
        ds_ok(e->ops->error(e->self)); /* a new run: no stale messages */
        int rc = e->ops->initial_state(e->self, &s, in->y + e->offset);
        if (rc != DS_OK)
            return component_fail(in, i, rc, err);
    }
    return handle_events(in, err);
}

typedef double (*root_fn)(ds_integrator *in, void *ctx);

/* Illinois-modified regula falsi for g(theta) rising through zero between
 * the start of the step (theta_a, y_a) and theta_b; each trial is
 * re-integrated from the start of the step.  Leaves the state at the root. */
static int locate(ds_integrator *in, double theta_a, const double *y_a, double theta_b,
                  double g_lo, double g_hi, root_fn g, void *ctx, ds_error *err)
{
    double lo = theta_a, hi = theta_b;
    int side = 0;
    for (int it = 0; it < 60; it++) {
        double tm = hi - g_hi * (hi - lo) / (g_hi - g_lo);
        if (!(tm > lo && tm < hi))
            tm = 0.5 * (lo + hi);
        int rc = redo_to(in, theta_a, y_a, tm, err);
        if (rc != DS_OK)
            return rc;
        double gm = g(in, ctx);
        if (fabs(gm) < 1e-10 || hi - lo < 1e-11)
            return DS_OK;
        if (gm < 0) {
            lo = tm;
            g_lo = gm;
            if (side == -1)
                g_hi *= 0.5;
            side = -1;
        } else {
            hi = tm;
            g_hi = gm;
            if (side == 1)
                g_lo *= 0.5;
            side = 1;
        }
    }
    return DS_OK;
}

static double event_g(ds_integrator *in, void *ctx)
{
    int i = *(int *)ctx;
    state_events(in, in->theta, in->y, in->g);
    return in->g[i];
}

/* Time relative to the target, scaled so the tolerance is in seconds. */
static double time_g(ds_integrator *in, void *ctx)
{
    return (in->y[0] - *(double *)ctx) * 1e3;
}

static int rhs_at(ds_integrator *in, double theta, const double *y, double *dy, ds_error *err)
{
    int rc = gsl_rhs(theta, y, dy, in->sys);
    return rc == GSL_SUCCESS ? DS_OK : map_gsl(in, rc, err);
}

/* Dense output for samples in (theta_a, in->theta]. */
static int emit_samples(ds_integrator *in, double theta_a, const double *y_a, ds_error *err)
{
    if (in->hook.sample == NULL)
        return DS_OK;
    /* Samples within 1e-9 rad past the step end belong to this step. */
    const double reach = in->theta + 1e-9;
    double ts = in->hook.next_sample(in->hook.user, theta_a);
    if (!(ts <= reach))
        return DS_OK;
    int n = in->sys->n, rc;
    if (!in->dy_a_valid && (rc = rhs_at(in, theta_a, y_a, in->dy_a, err)) != DS_OK)
        return rc;
    if ((rc = rhs_at(in, in->theta, in->y, in->dy_b, err)) != DS_OK)
        return rc;
    const double h = in->theta - theta_a;
    for (; ts <= reach; ts = in->hook.next_sample(in->hook.user, ts)) {
        double u = h > 0 ? (ts - theta_a) / h : 1.0;
        double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
        double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
        for (int i = 0; i < n; i++)
            in->y_s[i] =
                h00 * y_a[i] + h10 * h * in->dy_a[i] + h01 * in->y[i] + h11 * h * in->dy_b[i];
        rc = in->hook.sample(in->hook.user, ts, in->y_s);
        if (rc != DS_OK)
            return rc; /* the hook's owner has said why in err */
    }
    memcpy(in->dy_a, in->dy_b, (size_t)n * sizeof *in->dy_a);
    in->dy_a_valid = 1;
    return DS_OK;
}

int ds_integrator_advance(ds_integrator *in, double theta_end, double t_end, ds_error *err)
{
    ds_system *sys = in->sys;
    int n = sys->n;
    double *y_a = in->y_a;
    double *g = in->g;
    int rc = DS_OK;
    const double eps = 1e-12;
    int time_reached = 0;
    const long step_limit = in->steps + DS_INTEGRATOR_MAX_STEPS;
    while (rc == DS_OK && !time_reached && in->theta < theta_end - eps) {
        /* The next fixed event of any component. */
        double target = theta_end;
        for (int i = 0; i < sys->count; i++) {
            const ds_system_entry *en = &sys->entries[i];
            double ev =
                en->ops->next_event ? en->ops->next_event(en->self, in->theta) : INFINITY;
            if (ev < target)
                target = ev;
        }
        while (rc == DS_OK && in->theta < target - eps) {
            double theta_a = in->theta;
            memcpy(y_a, in->y, (size_t)n * sizeof *y_a);
            if (in->interrupt != NULL &&
                atomic_exchange_explicit(in->interrupt, 0, memory_order_acq_rel)) {
                rc = ds_fail(err, DS_ERR_INTERRUPTED,
                             "interrupted at crank angle %.3f deg, time %.9g s: the state is "
                             "that of the last accepted step",
                             in->theta * 180.0 / M_PI, in->y[0]);
                break;
            }
            if (in->steps >= step_limit) {
                rc = ds_fail(
                    err, DS_ERR_SOLVER,
                    "step limit of %ld steps in one call reached at crank angle %.3f deg "
                    "(stepper %s): the problem is too stiff for it",
                    (long)DS_INTEGRATOR_MAX_STEPS, in->theta * 180.0 / M_PI, in->type->name);
                break;
            }
            rc = step_to(in, fmin(target, in->theta + in->max_step), err);
            if (rc != DS_OK)
                break;
            in->steps++;
            /* State events: g rising through zero inside the step. */
            state_events(in, in->theta, in->y, g);
            int fired = -1;
            for (int i = 0; i < sys->count; i++)
                if (!isnan(in->g_prev[i]) && !isnan(g[i]) && in->g_prev[i] < 0 && g[i] >= 0)
                    fired = i;
            if (fired >= 0) {
                rc = locate(in, theta_a, y_a, in->theta, in->g_prev[fired], g[fired], event_g,
                            &fired, err);
            } else if (in->y[0] >= t_end) {
                double t0 = y_a[0];
                rc = locate(in, theta_a, y_a, in->theta, (t0 - t_end) * 1e3,
                            (in->y[0] - t_end) * 1e3, time_g, &t_end, err);
                time_reached = 1;
            }
            if (rc == DS_OK)
                rc = emit_samples(in, theta_a, y_a, err);
            ds_signals s;
            ds_system_signals(sys, in->theta, in->y, &s);
            /* Outputs of the accepted state first (manifold gas), so that
             * every component's accept_step sees the same state. */
            for (int i = 0; i < sys->count; i++) {
                ds_system_entry *e = &sys->entries[i];
                if (e->ops->prepare != NULL)
                    e->ops->prepare(e->self, &s, in->y + e->offset);
            }
            for (int i = 0; i < sys->count && rc == DS_OK; i++) {
                ds_system_entry *e = &sys->entries[i];
                int r = e->ops->accept_step
                            ? e->ops->accept_step(e->self, &s, in->y + e->offset)
                            : DS_OK;
                if (r != DS_OK)
                    rc = component_fail(in, i, r, err);
            }
            if (rc != DS_OK)
                break;
            if (fired >= 0) {
                rc = handle_events(in, err);
                continue;
            }
            if (time_reached) {
                state_events(in, in->theta, in->y, in->g_prev);
                break;
            }
            state_events(in, in->theta, in->y, in->g_prev);
        }
        if (rc == DS_OK && !time_reached && in->theta >= target - eps)
            rc = handle_events(in, err);
    }
    return rc;
}
