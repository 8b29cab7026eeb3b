/* The multi-cylinder engine: phasing, crankshaft dynamics, drivetrain,
 * co-simulation stepping, sampling, and refused bad wiring. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "components/cylinder.h"
#include "engine/csv_writer.h"
#include "dieselsim/dieselsim.h"
#include "testing.h"

#include "../examples/ddc_series60.h"

typedef struct rig {
    ds_context *ctx;
    ds_manifold *im, *em;
    ds_drivetrain *dt;
    ds_engine *eng;
} rig;

static const int order_i6[] = {1, 5, 3, 6, 2, 4};

/* An engine of n DDC cylinders; delays NULL: evenly in the given order. */
static void rig_open(rig *r, int n, const int *order, const double *delays, double load_inertia)
{
    ck_assert_int_eq(ds_context_new(&r->ctx), DS_OK);
    ds_manifold_new(&r->im, r->ctx, DS_MANIFOLD_PRESCRIBED, DDC60_BOOST_PA, DDC60_INTAKE_T,
                    0.0);
    ds_manifold_new(&r->em, r->ctx, DS_MANIFOLD_PRESCRIBED, DDC60_EXHAUST_PA, DDC60_EXHAUST_T,
                    DDC60_EXHAUST_FAR);
    ck_assert_int_eq(ds_engine_new(&r->eng, r->ctx), DS_OK);
    ds_cylinder_options o;
    ds_cylinder_options_init(&o, sizeof o);
    for (int i = 0; i < n; i++) {
        ds_cylinder *c;
        ck_assert_int_eq(ds_cylinder_new(&c, r->ctx, &o), DS_OK);
        ds_cylinder_connect(c, DS_PORT_INTAKE, r->im);
        ds_cylinder_connect(c, DS_PORT_EXHAUST, r->em);
        ck_assert_int_eq(ds_engine_add_cylinder(r->eng, c, delays ? delays[i] : 0.0), DS_OK);
        ds_cylinder_free(c); /* the engine holds it */
    }
    if (order != NULL)
        ck_assert_msg(ds_engine_set_firing_order(r->eng, n, order) == DS_OK, "%s",
                      ds_engine_last_error(r->eng));
    ck_assert_int_eq(ds_drivetrain_new(&r->dt, r->ctx, 4.0), DS_OK);
    ds_drivetrain_set_load_inertia(r->dt, load_inertia);
    ck_assert_int_eq(ds_engine_set_drivetrain(r->eng, r->dt), DS_OK);
    ds_engine_set_fuel(r->eng, DDC60_FULL_LOAD_FUEL_MG * 1e-6);
}

static void rig_close(rig *r)
{
    ds_engine_free(r->eng);
    ds_drivetrain_free(r->dt);
    ds_manifold_free(r->im);
    ds_manifold_free(r->em);
    ds_context_free(r->ctx);
}

static double value(rig *r, int id)
{
    double v = NAN;
    ck_assert_int_eq(ds_engine_value(r->eng, id, &v), DS_OK);
    return v;
}

static double cycle(rig *r, int id)
{
    double v = NAN;
    ck_assert_int_eq(ds_engine_cycle_value(r->eng, id, &v), DS_OK);
    return v;
}

static void advance(rig *r, double dt)
{
    int rc = ds_engine_advance_time(r->eng, dt);
    ck_assert_msg(rc == DS_OK, "advance failed (%d): %s", rc, ds_engine_last_error(r->eng));
}

/* ----- phasing ------------------------------------------------------------ */

typedef struct peaks {
    int n;
    double best[16], at[16]; /* running maximum of each cylinder in the window */
    double lo, hi;           /* reference-angle window [deg] */
} peaks;

static int find_peaks(ds_engine *eng, void *user)
{
    peaks *pk = user;
    double theta;
    ds_engine_value(eng, DS_EV_CRANK_ANGLE, &theta);
    if (theta < pk->lo || theta > pk->hi)
        return 0;
    for (int i = 0; i < pk->n; i++) {
        double p;
        ds_cylinder_value(ds_engine_cylinder(eng, i + 1), DS_CV_PRESSURE, &p);
        if (p > pk->best[i]) {
            pk->best[i] = p;
            pk->at[i] = theta;
        }
    }
    return 0;
}

START_TEST(six_cylinder_peaks_fall_120_deg_apart_in_firing_order)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 1000.0); /* huge load inertia: near-constant speed */
    static peaks pk;
    memset(&pk, 0, sizeof pk);
    pk.n = 6;
    pk.lo = 1440.0 + 300.0; /* third cycle, from 60 deg before cylinder 1's firing TDC */
    pk.hi = pk.lo + 720.0;
    ck_assert_int_eq(ds_engine_set_sampler(r.eng, find_peaks, 0.1, &pk), DS_OK);
    ck_assert_int_eq(ds_engine_start(r.eng, DDC60_RATED_RPM), DS_OK);
    ck_assert_int_eq(ds_engine_advance_angle(r.eng, pk.hi + 1.0), DS_OK);
    for (int k = 0; k < 6; k++) {
        int c = order_i6[k] - 1, next = order_i6[(k + 1) % 6] - 1;
        double gap = pk.at[next] - pk.at[c];
        if (gap < 0)
            gap += 720.0;
        ck_assert_msg(fabs(gap - 120.0) < 0.3, "cylinder %d -> %d peaks %.2f deg apart", c + 1,
                      next + 1, gap);
        ck_assert_double_gt(pk.best[c], 12e6);
    }
    rig_close(&r);
}
END_TEST

/* The reciprocating inertia torque summed over an inline 6: zero mean, and
 * per crank revolution only the harmonics of order 3, 6, ... survive, the
 * third at six times one cylinder's. */
static void harmonic(const double *f, int n, int order, double *amp)
{
    double a = 0, b = 0;
    for (int i = 0; i < n; i++) {
        double x = 2.0 * M_PI * order * i / n;
        a += f[i] * cos(x);
        b += f[i] * sin(x);
    }
    *amp = 2.0 * hypot(a, b) / n;
}

START_TEST(inline6_inertia_torque_has_theoretical_harmonics)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 21.0);
    ds_cylinder *c1 = ds_engine_cylinder(r.eng, 1);
    const double omega = DDC60_RATED_RPM * M_PI / 30.0;
    enum { N = 3600 };
    static double one[N], sum[N];
    double delay[6];
    for (int k = 0; k < 6; k++)
        ds_engine_get_firing_delay(r.eng, k + 1, &delay[k]);
    double mean = 0, amp = 0;
    for (int i = 0; i < N; i++) {
        double th = 2.0 * M_PI * i / N;
        one[i] = ds_cylinder_inertia_torque(c1, th, omega, 0.0);
        sum[i] = 0;
        for (int k = 0; k < 6; k++)
            sum[i] += ds_cylinder_inertia_torque(c1, th - delay[k] * M_PI / 180.0, omega, 0.0);
        mean += sum[i] / N;
        amp = fmax(amp, fabs(sum[i]));
    }
    double single3, total3;
    harmonic(one, N, 3, &single3);
    harmonic(sum, N, 3, &total3);
    ck_assert_msg(fabs(mean) < 1e-9 * amp, "mean %.3g N m", mean);
    ck_assert_msg(fabs(total3 / (6.0 * single3) - 1.0) < 1e-9, "3rd order %.6g vs 6 x %.6g",
                  total3, single3);
    for (int order = 1; order <= 8; order++) {
        if (order % 3 == 0)
            continue;
        double a;
        harmonic(sum, N, order, &a);
        ck_assert_msg(a < 1e-9 * total3, "order %d amplitude %.3g N m", order, a);
    }
    rig_close(&r);
}
END_TEST

/* Cylinders whose cycle began before the start motor until their first
 * complete cycle: none burns fuel before its own next intake TDC. */
typedef struct partial {
    double delay[6];
    int violations, fired_later;
} partial;

static int check_partial(ds_engine *eng, void *user)
{
    partial *pc = user;
    double theta;
    ds_engine_value(eng, DS_EV_CRANK_ANGLE, &theta);
    for (int k = 0; k < 6; k++) {
        double xb;
        ds_cylinder_value(ds_engine_cylinder(eng, k + 1), DS_CV_BURNED_FRACTION, &xb);
        double first_cycle_start = pc->delay[k] == 0.0 ? 0.0 : pc->delay[k];
        if (theta < first_cycle_start && xb > 0)
            pc->violations++;
        if (theta > first_cycle_start + 400.0 && xb > 0.5)
            pc->fired_later |= 1 << k;
    }
    return 0;
}

START_TEST(partial_first_cycles_are_motored)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 21.0);
    static partial pc;
    memset(&pc, 0, sizeof pc);
    for (int k = 0; k < 6; k++)
        ds_engine_get_firing_delay(r.eng, k + 1, &pc.delay[k]);
    ds_engine_set_sampler(r.eng, check_partial, 2.0, &pc);
    ck_assert_int_eq(ds_engine_start(r.eng, 1200.0), DS_OK);
    ck_assert_int_eq(ds_engine_advance_angle(r.eng, 1440.0 + 720.0), DS_OK);
    ck_assert_int_eq(pc.violations, 0);
    ck_assert_int_eq(pc.fired_later, 0x3f);
    rig_close(&r);
}
END_TEST

/* ----- crankshaft dynamics ------------------------------------------------ */

/* Quadratic load T = c w^2 (e.g. a propeller): a stable operating point. */
static int quadratic_load(double omega, double time, double *torque, void *user)
{
    (void)time;
    *torque = *(double *)user * omega * omega;
    return 0;
}

START_TEST(speed_settles_where_brake_torque_equals_load)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 21.0);
    static double c = 1400.0 / (188.5 * 188.5); /* 1400 N m at 1800 rpm */
    ds_drivetrain_set_load_callback(r.dt, quadratic_load, &c);
    ds_engine_set_fuel(r.eng, 150e-6);
    ck_assert_int_eq(ds_engine_start(r.eng, 1500.0), DS_OK);
    advance(&r, 8.0);
    double tb = cycle(&r, DS_EC_BRAKE_TORQUE), tl = cycle(&r, DS_EC_LOAD_TORQUE);
    double n0 = cycle(&r, DS_EC_MEAN_SPEED);
    advance(&r, 0.5);
    double n1 = cycle(&r, DS_EC_MEAN_SPEED);
    ck_assert_msg(fabs(tb / tl - 1.0) < 3e-3, "brake %.2f N m vs load %.2f N m", tb, tl);
    ck_assert_msg(fabs(n1 - n0) < 1.0, "speed still moving: %.2f -> %.2f rpm", n0, n1);
    ck_assert_msg(n1 > 1500.0 && n1 < 2300.0, "settled at %.1f rpm", n1);
    rig_close(&r);
}
END_TEST

START_TEST(fuel_cut_decelerates_as_friction_predicts)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 21.0);
    ds_engine_set_fuel(r.eng, 0.0);
    ck_assert_int_eq(ds_engine_start(r.eng, 2000.0), DS_OK);
    ck_assert_int_eq(ds_engine_advance_angle(r.eng, 720.0 * 2), DS_OK);
    double t0 = value(&r, DS_EV_TIME), w0 = value(&r, DS_EV_OMEGA);
    ck_assert_int_eq(ds_engine_advance_angle(r.eng, 720.0), DS_OK);
    double t1 = value(&r, DS_EV_TIME), w1 = value(&r, DS_EV_OMEGA);
    double i_total = 4.0 + 21.0;
    double tf = cycle(&r, DS_EC_FRICTION_TORQUE), ti = cycle(&r, DS_EC_INDICATED_TORQUE);
    /* Measured deceleration against (T_f - T_ind)/(I_e + I_L): friction plus
     * the motoring (pumping and heat-loss) torque of the unfired cylinders. */
    double decel = (w0 - w1) / (t1 - t0), predicted = (tf - ti) / i_total;
    ck_assert_msg(fabs(decel / predicted - 1.0) < 0.01, "decel %.4f vs predicted %.4f rad/s^2",
                  decel, predicted);
    ck_assert_double_lt(ti, 0.0); /* an unfired engine absorbs work */
    /* Energy of the shaft over the cycle: the indicated torque includes the
     * reciprocating inertia torques, so 1/2 (I_e + I_L)(w1^2 - w0^2) equals
     * the brake work exactly. */
    double de = 0.5 * i_total * (w1 * w1 - w0 * w0);
    double work = (ti - tf) * 4.0 * M_PI;
    ck_assert_msg(fabs(de / work - 1.0) < 1e-4, "kinetic energy change %.3f J, work %.3f J", de,
                  work);
    rig_close(&r);
}
END_TEST

START_TEST(four_cylinder_and_v8_run)
{
    static const int order_i4[] = {1, 3, 4, 2};
    static const int order_v8[] = {1, 8, 4, 3, 6, 5, 7, 2};
    static const double uneven[] = {0.0, 270.0, 450.0}; /* uneven firing too */
    struct {
        int n;
        const int *order;
        const double *delays;
    } layouts[] = {{4, order_i4, NULL}, {8, order_v8, NULL}, {3, NULL, uneven}};
    for (size_t l = 0; l < sizeof layouts / sizeof layouts[0]; l++) {
        rig r;
        rig_open(&r, layouts[l].n, layouts[l].order, layouts[l].delays, 21.0);
        ds_engine_set_fuel(r.eng, 120e-6);
        ck_assert_int_eq(ds_engine_start(r.eng, 1500.0), DS_OK);
        advance(&r, 0.3);
        double n = value(&r, DS_EV_SPEED), tb = cycle(&r, DS_EC_BRAKE_TORQUE);
        ck_assert_msg(isfinite(n) && n > 1400 && tb > 0, "layout %zu: %.1f rpm, %.1f N m", l, n,
                      tb);
        /* Brake torque scales with the number of cylinders. */
        ck_assert_msg(fabs(tb / layouts[l].n / 180.0 - 1.0) < 0.25, "layout %zu: %.1f N m", l,
                      tb);
        for (int k = 1; k <= layouts[l].n; k++) {
            double fired;
            ds_cylinder_cycle_value(ds_engine_cylinder(r.eng, k), DS_CYCLE_FIRED, &fired);
            ck_assert_double_eq(fired, 1.0);
        }
        rig_close(&r);
    }
}
END_TEST

/* ----- drivetrain ---------------------------------------------------------- */

START_TEST(vehicle_load_inertia_follows_eq5)
{
    ds_context *ctx;
    ds_drivetrain *dt;
    ds_context_new(&ctx);
    ck_assert_int_eq(ds_drivetrain_new(&dt, ctx, 4.0), DS_OK);
    /* M916 truck, 59 000 kg, 0.55 m tires, first gear 12.0, final drive 5.57. */
    ck_assert_int_eq(ds_drivetrain_set_vehicle(dt, 59000.0, 0.55, 0.0), DS_OK);
    ck_assert_int_eq(ds_drivetrain_set_gears(dt, 12.0, 5.57, 1.0), DS_OK);
    double il;
    ds_drivetrain_get_load_inertia(dt, &il);
    double expect = 59000.0 * 0.55 * 0.55 / pow(12.0 * 5.57, 2);
    ck_assert_double_eq_tol(il, expect, 1e-12 * expect);
    /* The transfer case's 2.23 divides it by 2.23^2 = 4.97: the paper's 21 -> 4.2. */
    ds_drivetrain_set_gears(dt, 12.0, 5.57, 2.23);
    double il2;
    ds_drivetrain_get_load_inertia(dt, &il2);
    ck_assert_double_eq_tol(il / il2, 2.23 * 2.23, 1e-12);
    ck_assert_int_eq(ds_drivetrain_set_gears(dt, 0.0, 5.57, 1.0), DS_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(ds_drivetrain_last_error(dt), "gearbox"));
    /* A schedule is linear between points and constant outside. */
    const double t[] = {0.0, 1.0, 3.0}, q[] = {0.0, 100.0, 300.0};
    ck_assert_int_eq(ds_drivetrain_set_load_schedule(dt, 3, t, q), DS_OK);
    double v;
    ds_drivetrain_load_torque(dt, 100.0, 2.0, &v);
    ck_assert_double_eq_tol(v, 200.0, 1e-12);
    ds_drivetrain_load_torque(dt, 100.0, 9.0, &v);
    ck_assert_double_eq_tol(v, 300.0, 1e-12);
    const double tbad[] = {0.0, 1.0, 1.0};
    ck_assert_int_eq(ds_drivetrain_set_load_schedule(dt, 3, tbad, q), DS_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(ds_drivetrain_last_error(dt), "time[2]"));
    ds_drivetrain_free(dt);
    ds_context_free(ctx);
}
END_TEST

START_TEST(lower_load_inertia_accelerates_faster)
{
    double gain[2];
    const double inertia[2] = {21.0, 4.2};
    for (int k = 0; k < 2; k++) {
        rig r;
        rig_open(&r, 6, order_i6, NULL, inertia[k]);
        ck_assert_int_eq(ds_engine_start(r.eng, 1000.0), DS_OK);
        advance(&r, 0.3);
        gain[k] = value(&r, DS_EV_SPEED) - 1000.0;
        rig_close(&r);
    }
    ck_assert_double_gt(gain[0], 0.0);
    /* Same torque, (4 + 4.2)/(4 + 21) of the inertia: about 3 times faster. */
    ck_assert_msg(gain[1] / gain[0] > 2.5 && gain[1] / gain[0] < 3.5, "gains %.1f, %.1f rpm",
                  gain[0], gain[1]);
}
END_TEST

/* ----- co-simulation and sampling ------------------------------------------ */

START_TEST(cosim_steps_end_on_time_and_match_one_long_step)
{
    rig a, b;
    rig_open(&a, 6, order_i6, NULL, 21.0);
    rig_open(&b, 6, order_i6, NULL, 21.0);
    ds_drivetrain_set_load_torque(a.dt, 1200.0);
    ds_drivetrain_set_load_torque(b.dt, 1200.0);
    ck_assert_int_eq(ds_engine_start(a.eng, 1800.0), DS_OK);
    ck_assert_int_eq(ds_engine_start(b.eng, 1800.0), DS_OK);
    for (int i = 1; i <= 200; i++) {
        advance(&a, 1e-3);
        ck_assert_double_eq_tol(value(&a, DS_EV_TIME), i * 1e-3, 1e-9);
    }
    advance(&b, 0.2);
    ck_assert_double_eq_tol(value(&b, DS_EV_TIME), 0.2, 1e-9);
    double na = value(&a, DS_EV_SPEED), nb = value(&b, DS_EV_SPEED);
    ck_assert_msg(fabs(na - nb) < 0.05, "1 ms steps %.4f rpm, one step %.4f rpm", na, nb);
    rig_close(&a);
    rig_close(&b);
}
END_TEST

typedef struct grid {
    int n;
    double first, last, worst;
} grid;

static int on_grid(ds_engine *eng, void *user)
{
    grid *g = user;
    double theta;
    ds_engine_value(eng, DS_EV_CRANK_ANGLE, &theta);
    if (g->n == 0)
        g->first = theta;
    g->worst = fmax(g->worst, fabs(theta - round(theta)));
    g->last = theta;
    g->n++;
    return 0;
}

START_TEST(sampler_hits_every_degree_without_changing_results)
{
    rig a, b;
    rig_open(&a, 6, order_i6, NULL, 21.0);
    rig_open(&b, 6, order_i6, NULL, 21.0);
    static grid g;
    memset(&g, 0, sizeof g);
    ck_assert_int_eq(ds_engine_set_sampler(a.eng, on_grid, 1.0, &g), DS_OK);
    ds_engine_start(a.eng, 1500.0);
    ds_engine_start(b.eng, 1500.0);
    ck_assert_int_eq(ds_engine_advance_angle(a.eng, 1440.0), DS_OK);
    ck_assert_int_eq(ds_engine_advance_angle(b.eng, 1440.0), DS_OK);
    ck_assert_int_eq(g.n, 1440);
    ck_assert_double_eq_tol(g.first, 1.0, 1e-9);
    ck_assert_double_eq_tol(g.last, 1440.0, 1e-9);
    ck_assert_double_lt(g.worst, 1e-9);
    /* Sampling only reads: the trajectory is bit-identical. */
    ck_assert(value(&a, DS_EV_OMEGA) == value(&b, DS_EV_OMEGA));
    rig_close(&a);
    rig_close(&b);
}
END_TEST

/* ----- steppers ----------------------------------------------------------- */

static const char *const steppers[] = {"rk2",   "rk4",     "rkf45", "rkck",
                                       "rk8pd", "msadams", "msbdf"};

static void steady(rig *r, const char *stepper, double tol, double hmax)
{
    rig_open(r, 6, order_i6, NULL, 21.0);
    ds_drivetrain_set_load_torque(r->dt, 1600.0);
    ds_run_options ro;
    ds_run_options_init(&ro, sizeof ro);
    ro.stepper = stepper;
    if (tol > 0) {
        ro.rel_tol = ro.abs_tol = tol;
        ro.max_step_deg = hmax;
    }
    ck_assert_int_eq(ds_engine_set_run_options(r->eng, &ro), DS_OK);
    ck_assert_int_eq(ds_engine_start(r->eng, DDC60_RATED_RPM), DS_OK);
    ck_assert_int_eq(ds_engine_advance_angle(r->eng, 720.0 * 4), DS_OK);
}

START_TEST(every_stepper_agrees_with_reference)
{
    rig ref, r;
    steady(&ref, "rk8pd", 1e-10, 0.5);
    steady(&r, steppers[_i], 0, 0);
    static const int q[] = {DS_EC_BRAKE_TORQUE, DS_EC_BSFC, DS_EC_MEAN_SPEED};
    for (size_t k = 0; k < sizeof q / sizeof q[0]; k++) {
        double a = cycle(&r, q[k]), b = cycle(&ref, q[k]);
        ck_assert_msg(fabs(a / b - 1) < 5e-3, "%s: %s %.6g vs %.6g", steppers[_i],
                      ds_engine_cycle_name(q[k]), a, b);
    }
    /* The ripple (about 2 rpm) is a difference of speeds each integrated to
     * the relative tolerance 1e-5 (0.02 rpm): compared absolutely. */
    double ra = cycle(&r, DS_EC_SPEED_RIPPLE), rb = cycle(&ref, DS_EC_SPEED_RIPPLE);
    ck_assert_msg(fabs(ra - rb) < 0.05, "%s: ripple %.4f vs %.4f rpm", steppers[_i], ra, rb);
    for (int k = 1; k <= 6; k++) {
        double a, b;
        ds_cylinder_cycle_value(ds_engine_cylinder(r.eng, k), DS_CYCLE_PEAK_PRESSURE, &a);
        ds_cylinder_cycle_value(ds_engine_cylinder(ref.eng, k), DS_CYCLE_PEAK_PRESSURE, &b);
        ck_assert_msg(fabs(a / b - 1) < 5e-3, "%s: cylinder %d peak %.6g vs %.6g", steppers[_i],
                      k, a, b);
    }
    rig_close(&ref);
    rig_close(&r);
}
END_TEST

/* The CSV writer's own number formatting: what printf's %.Nf gives, to the
 * nearest of the last digit, whatever the magnitude and sign; the
 * non-finite values and the magnitudes beyond exact integers too. */
START_TEST(csv_numbers_read_back_to_half_a_last_digit)
{
    char mine[64], ref[64];
    unsigned long x = 12345;
    int exact = 0, n_kept = 0;
    for (int k = 0; k < 20000; k++) {
        x = x * 6364136223846793005ul + 1442695040888963407ul;
        const double mag = pow(10.0, (double)(x >> 40) / (double)(1ul << 24) * 14.0 - 5.0);
        const double v = (x & 1 ? -1.0 : 1.0) * mag * (double)(x >> 11) / 9007199254740992.0;
        const int dec = (int)(x % 10);
        size_t len = ds_format_fixed(mine, v, dec);
        mine[len] = '\0';
        snprintf(ref, sizeof ref, "%.*f", dec, v);
        if (fabs(v) * pow(10.0, dec) < 9e15) { /* all digits kept: compare with printf */
            /* printf writes "-0.00" for a small negative value, the writer "0.00" */
            const char *r =
                ref[0] == '-' && strspn(ref + 1, "0.") == strlen(ref + 1) ? ref + 1 : ref;
            exact += strcmp(mine, r) == 0;
            n_kept++;
        }
        const double back = strtod(mine, NULL);
        ck_assert_msg(fabs(back - v) <= 0.5000001 * pow(10.0, -dec) + fabs(v) * 1e-15,
                      "%.17g with %d decimals: \"%s\" (printf \"%s\")", v, dec, mine, ref);
        ck_assert_msg(strchr(mine, '.') != NULL || dec == 0, "\"%s\"", mine);
    }
    /* the strings differ from printf's only where the product v * 10^N is a
     * hair from a half (double rounding) */
    ck_assert_msg(exact > n_kept * 99 / 100, "%d of %d as printf", exact, n_kept);
    const struct {
        double v;
        int dec;
        const char *text;
    } fixed[] = {{0.0, 6, "0.000000"},      {1.5, 0, "2"},
                 {-2.25, 1, "-2.3"},        {123.456789, 6, "123.456789"},
                 {1e20, 3, "1.000000e+20"}, {NAN, 6, "nan"},
                 {INFINITY, 6, "inf"},      {-INFINITY, 2, "-inf"}};
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        size_t len = ds_format_fixed(mine, fixed[i].v, fixed[i].dec);
        mine[len] = '\0';
        ck_assert_str_eq(mine, fixed[i].text);
    }
}
END_TEST

/* ----- bad wiring ---------------------------------------------------------- */

START_TEST(bad_wiring_is_refused)
{
    ds_context *ctx;
    ds_engine *e;
    ds_drivetrain *dt;
    ds_context_new(&ctx);
    ck_assert_int_eq(ds_engine_new(&e, ctx), DS_OK);
    ck_assert_int_eq(ds_engine_start(e, 1000), DS_ERR_STATE);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(e), "no cylinders"));
    ck_assert_int_eq(ds_drivetrain_new(&dt, ctx, -4.0), DS_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(ds_context_last_error(ctx), "engine_inertia"));
    ck_assert_int_eq(ds_drivetrain_new(&dt, ctx, 4.0), DS_OK);
    ck_assert_int_eq(ds_drivetrain_set_load_inertia(dt, -21.0), DS_ERR_INVALID);
    ck_assert_int_eq(ds_drivetrain_set_load_inertia(dt, NAN), DS_ERR_INVALID);
    ck_assert_int_eq(ds_engine_add_cylinder(e, NULL, 0), DS_ERR_NULL);
    ds_cylinder_options o;
    ds_cylinder_options_init(&o, sizeof o);
    ds_cylinder *c[3];
    for (int i = 0; i < 3; i++) {
        ds_cylinder_new(&c[i], ctx, &o);
        ck_assert_int_eq(ds_engine_add_cylinder(e, c[i], 0.0), DS_OK);
    }
    ck_assert_int_eq(ds_engine_add_cylinder(e, c[0], 0.0), DS_ERR_INVALID);
    ck_assert_int_eq(ds_engine_add_cylinder(e, c[0], -10.0), DS_ERR_INVALID);
    const int dup[] = {1, 2, 2}, short_order[] = {1, 2}, no_ref[] = {2, 1, 3};
    ck_assert_int_eq(ds_engine_set_firing_order(e, 3, dup), DS_ERR_INVALID);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(e), "twice"));
    ck_assert_int_eq(ds_engine_set_firing_order(e, 2, short_order), DS_ERR_INVALID);
    ck_assert_int_eq(ds_engine_set_firing_order(e, 3, no_ref), DS_ERR_INVALID);
    ck_assert_int_eq(ds_engine_start(e, 1000), DS_ERR_STATE);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(e), "drivetrain"));
    ds_engine_set_drivetrain(e, dt);
    ck_assert_int_eq(ds_engine_start(e, 1000), DS_ERR_STATE); /* ports not connected */
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(e), "cylinder 1"));
    ds_run_options ro;
    ds_run_options_init(&ro, sizeof ro);
    ro.stepper = "rk45-imaginary";
    ck_assert_int_eq(ds_engine_set_run_options(e, &ro), DS_ERR_UNKNOWN_NAME);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(e), "stepper"));
    ck_assert_int_eq(ds_engine_advance_time(e, 0.1), DS_ERR_STATE);
    /* A cylinder belongs to one engine. */
    ds_engine *e2;
    ds_engine_new(&e2, ctx);
    ck_assert_int_eq(ds_engine_add_cylinder(e2, c[1], 0.0), DS_ERR_STATE);
    ds_engine_free(e2);
    for (int i = 0; i < 3; i++)
        ds_cylinder_free(c[i]);
    ds_engine_free(e);
    ds_drivetrain_free(dt);
    ds_context_free(ctx);
}
END_TEST

START_TEST(stall_ends_cleanly)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 4.2);
    ds_engine_set_fuel(r.eng, 0.0);
    ds_drivetrain_set_load_torque(r.dt, 3000.0);
    ck_assert_int_eq(ds_engine_start(r.eng, 800.0), DS_OK);
    int rc = ds_engine_advance_time(r.eng, 5.0);
    ck_assert_int_eq(rc, DS_ERR_STALL);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(r.eng), "stall"));
    double n = value(&r, DS_EV_SPEED), t = value(&r, DS_EV_TIME);
    ck_assert_msg(isfinite(n) && n > 0 && n < 100, "stopped at %.2f rpm", n);
    ck_assert(isfinite(t) && t > 0 && t < 5.0);
    rig_close(&r);
}
END_TEST

START_TEST(overspeed_ends_cleanly)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 4.2);
    ds_engine_set_fuel(r.eng, 182e-6); /* no governor, no load: it runs away */
    ck_assert_int_eq(ds_engine_set_overspeed(r.eng, 20.0), DS_ERR_INVALID);
    ck_assert_int_eq(ds_engine_set_overspeed(r.eng, 2500.0), DS_OK);
    ck_assert_int_eq(ds_engine_start(r.eng, 1800.0), DS_OK);
    ck_assert_int_eq(ds_engine_advance_time(r.eng, 5.0), DS_ERR_OVERSPEED);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(r.eng), "overspeed"));
    double n = value(&r, DS_EV_SPEED);
    ck_assert_msg(n > 2500.0 && n < 2550.0, "stopped at %.2f rpm", n);
    rig_close(&r);
}
END_TEST

static int stop_load(double omega, double time, double *torque, void *user)
{
    (void)omega;
    (void)user;
    *torque = 0;
    return time > 0.01;
}

START_TEST(load_callback_can_stop_the_run)
{
    rig r;
    rig_open(&r, 6, order_i6, NULL, 21.0);
    ds_drivetrain_set_load_callback(r.dt, stop_load, NULL);
    ck_assert_int_eq(ds_engine_start(r.eng, 1200.0), DS_OK);
    ck_assert_int_eq(ds_engine_advance_time(r.eng, 0.1), DS_ERR_CALLBACK);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(r.eng), "load callback"));
    double t = value(&r, DS_EV_TIME);
    ck_assert(t <= 0.0101 && t > 0.0);
    rig_close(&r);
}
END_TEST

int main(void)
{
    const testing_case cases[] = {
        {"phasing", six_cylinder_peaks_fall_120_deg_apart_in_firing_order},
        {"inertia_harmonics", inline6_inertia_torque_has_theoretical_harmonics},
        {"partial_cycles", partial_first_cycles_are_motored},
        {"settles", speed_settles_where_brake_torque_equals_load},
        {"fuel_cut", fuel_cut_decelerates_as_friction_predicts},
        {"layouts", four_cylinder_and_v8_run},
        {"eq5", vehicle_load_inertia_follows_eq5},
        {"inertia", lower_load_inertia_accelerates_faster},
        {"cosim", cosim_steps_end_on_time_and_match_one_long_step},
        {"sampler", sampler_hits_every_degree_without_changing_results},
        {"csv_numbers", csv_numbers_read_back_to_half_a_last_digit},
        {"bad_wiring", bad_wiring_is_refused},
        {"stall", stall_ends_cleanly},
        {"overspeed", overspeed_ends_cleanly},
        {"load_callback", load_callback_can_stop_the_run},
    };
    Suite *s = testing_suite("engine", cases, sizeof cases / sizeof cases[0], 120, NULL, NULL);
    TCase *tc = tcase_create("steppers");
    tcase_set_timeout(tc, 300);
    tcase_add_loop_test(tc, every_stepper_agrees_with_reference, 0,
                        (int)(sizeof steppers / sizeof steppers[0]));
    suite_add_tcase(s, tc);
    return testing_run(s);
}
