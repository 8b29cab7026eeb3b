/* Zero speed through the public API: the engine stands still, cranks from
 * rest with a starter, stalls to rest under a load it cannot carry, rocks
 * back at stop without repeating its crank-angle bookkeeping, and restarts.
 * The DDC Series 60 with its manifolds at the idle state (ambient intake:
 * the engine is not boosted while cranking). */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dieselsim/dieselsim.h"
#include "testing.h"

#include "../examples/ddc60_engine.h"

#define DT 1e-3 /* the host's step [s] */

/* A starter of the 7-9 kW class that turns heavy-duty diesels of this
 * size: a DC motor's straight line through its stall torque and free
 * speed, referred to the crankshaft. */
static const double starter_rpm[] = {0.0, 400.0};
static const double starter_nm[] = {1200.0, 0.0};

#define IDLE_RPM 600.0

typedef struct run {
    ddc60 d;
    ds_governor *gov;
    double host; /* the host's clock, accumulated as the library does */
    double rpm_min, theta_max;
    int stalls;
} run;

static void open_run(run *r, int governed)
{
    memset(r, 0, sizeof *r);
    ck_assert_int_eq(ddc60_open(&r->d, DDC60_PRESCRIBED, 0.0), DS_OK);
    ds_manifold_set_state(r->d.intake, DDC60_IDLE_BOOST_PA, DDC60_IDLE_INTAKE_T, 0.0);
    ds_manifold_set_state(r->d.exhaust, DDC60_IDLE_EXHAUST_PA, DDC60_IDLE_EXHAUST_T,
                          DDC60_EXHAUST_FAR);
    ck_assert_int_eq(ds_drivetrain_set_starter(r->d.dt, 2, starter_rpm, starter_nm), DS_OK);
    if (governed) {
        /* an all-speed PI governor holding idle, under the full-load curve */
        ds_governor_new(&r->gov, r->d.ctx);
        ck_assert_int_eq(ds_governor_set_pi(r->gov, IDLE_RPM, 0.2e-6, 0.4e-6, 20e-6), DS_OK);
        ck_assert_int_eq(ds_governor_set_full_load_ddc60(r->gov), DS_OK);
        ck_assert_int_eq(ds_engine_set_governor(r->d.eng, r->gov), DS_OK);
    }
    r->rpm_min = INFINITY;
    r->theta_max = -INFINITY;
}

static void close_run(run *r)
{
    ds_governor_free(r->gov);
    ddc60_close(&r->d);
}

static double value(run *r, int id)
{
    double v = NAN;
    ck_assert_int_eq(ds_engine_value(r->d.eng, id, &v), DS_OK);
    return v;
}

/* One host step: lands on the host's clock, except the call that reports
 * a stall (once), which returns early where the speed fell below the stall
 * speed (the host then goes on from the engine's time). */
static void step(run *r)
{
    int rc = ds_engine_advance_time(r->d.eng, DT);
    ck_assert_msg(rc == DS_OK || rc == DS_ERR_STALL, "t = %g s: %s", r->host,
                  ds_engine_last_error(r->d.eng));
    if (rc == DS_ERR_STALL) {
        r->stalls++;
        const double t = value(r, DS_EV_TIME);
        ck_assert(t > r->host && t <= r->host + DT);
        r->host = t;
    } else {
        r->host += DT;
    }
    ck_assert_msg(value(r, DS_EV_TIME) == r->host, "engine at %.17g s, host at %.17g s",
                  value(r, DS_EV_TIME), r->host);
    r->rpm_min = fmin(r->rpm_min, value(r, DS_EV_SPEED));
    r->theta_max = fmax(r->theta_max, value(r, DS_EV_CRANK_ANGLE));
    /* the cycle count follows the highest crank angle reached, never the
     * rocking back and forth at stop */
    ck_assert_double_eq(value(r, DS_EV_CYCLE), floor(r->theta_max / 720.0 + 1e-9));
}

static void steps(run *r, int n)
{
    for (int k = 0; k < n; k++)
        step(r);
}

/* Cranks with the starter until the engine runs on its own (the starter
 * is released at 350 rpm, as a driver lets the key go), within 2 s. */
static void crank(run *r)
{
    ck_assert_int_eq(ds_drivetrain_set_starter_on(r->d.dt, 1), DS_OK);
    for (int k = 0; k < 2000 && value(r, DS_EV_SPEED) < 350.0; k++) {
        step(r);
        ck_assert_double_ge(value(r, DS_EV_STARTER_TORQUE), 0.0);
    }
    ck_assert_double_ge(value(r, DS_EV_SPEED), 350.0);
    ck_assert_int_eq(ds_drivetrain_set_starter_on(r->d.dt, 0), DS_OK);
}

START_TEST(rest_is_a_valid_state)
{
    run r;
    open_run(&r, 1);
    ck_assert_int_eq(ds_engine_start(r.d.eng, 0.0), DS_OK);
    steps(&r, 200);
    /* held by friction: exactly at rest, while the gas settles */
    ck_assert_double_eq(value(&r, DS_EV_SPEED), 0.0);
    ck_assert_double_eq(value(&r, DS_EV_CRANK_ANGLE), 0.0);
    ck_assert_double_eq(value(&r, DS_EV_MOTION), 0.0);
    ck_assert_double_eq(value(&r, DS_EV_ACCELERATION), 0.0);
    for (int i = 0; i < 6; i++) {
        double p;
        ds_cylinder *c = ds_engine_cylinder(r.d.eng, i + 1);
        ck_assert_int_eq(ds_cylinder_value(c, DS_CV_PRESSURE, &p), DS_OK);
        ck_assert(isfinite(p) && p > 0.5e5);
    }
    /* the crank angle cannot advance at rest: a distinct status, state kept */
    ck_assert_int_eq(ds_engine_advance_angle(r.d.eng, 10.0), DS_ERR_STALL);
    ck_assert_ptr_nonnull(strstr(ds_engine_last_error(r.d.eng), "at rest"));
    ck_assert_double_eq(value(&r, DS_EV_SPEED), 0.0);
    ck_assert_double_eq(value(&r, DS_EV_CRANK_ANGLE), 0.0);
    r.host = value(&r, DS_EV_TIME); /* it took one step in time to find that */
    steps(&r, 10);                  /* and time goes on */
    close_run(&r);
}
END_TEST

START_TEST(cranks_stalls_to_rest_and_restarts)
{
    run r;
    open_run(&r, 1);
    ck_assert_int_eq(ds_engine_set_stall_speed(r.d.eng, 150.0), DS_OK);
    ck_assert_int_eq(ds_engine_start(r.d.eng, 0.0), DS_OK);
    steps(&r, 100);
    for (int start = 0; start < 2; start++) {
        const double t0 = r.host;
        crank(&r);
        fprintf(stderr, "start %d: runs on its own at %.3f s after the key\n", start + 1,
                r.host - t0);
        while (r.host < t0 + 4.0)
            step(&r);
        /* idling under the governor, having fired: every cylinder burned */
        const double rpm = value(&r, DS_EV_SPEED);
        ck_assert_msg(fabs(rpm - IDLE_RPM) < 0.1 * IDLE_RPM, "start %d: %g rpm at 4 s",
                      start + 1, rpm);
        ck_assert_double_eq(value(&r, DS_EV_MOTION), 1.0);
        for (int i = 0; i < 6; i++) {
            ds_cylinder *c = ds_engine_cylinder(r.d.eng, i + 1);
            double fired, burned;
            ck_assert_int_eq(ds_cylinder_cycle_value(c, DS_CYCLE_FIRED, &fired), DS_OK);
            ck_assert_int_eq(ds_cylinder_cycle_value(c, DS_CYCLE_BURNED_FUEL, &burned), DS_OK);
            ck_assert(fired == 1.0 && burned > 0.0);
        }
        ck_assert_int_eq(r.stalls, 0); /* not while cranking nor idling */
        /* a load it cannot carry: one stall report, then down to rest */
        ds_drivetrain_set_load_torque(r.d.dt, 3000.0);
        for (int k = 0; k < 1000 && value(&r, DS_EV_MOTION) != 0.0; k++)
            step(&r);
        ck_assert_int_eq(r.stalls, 1);
        ck_assert_double_eq(value(&r, DS_EV_MOTION), 0.0);
        const double theta_rest = value(&r, DS_EV_CRANK_ANGLE);
        steps(&r, 500); /* held at rest by the load and friction */
        ck_assert_double_eq(value(&r, DS_EV_SPEED), 0.0);
        ck_assert_double_eq(value(&r, DS_EV_CRANK_ANGLE), theta_rest);
        size_t size;
        ck_assert_int_eq(ds_engine_state_size(r.d.eng, &size), DS_OK);
        double cycle_torque;
        ck_assert_int_eq(ds_engine_cycle_value(r.d.eng, DS_EC_BRAKE_TORQUE, &cycle_torque),
                         DS_OK);
        ds_drivetrain_set_load_torque(r.d.dt, 0.0); /* the clutch opens: restart */
        r.stalls = 0;
    }
    close_run(&r);
}
END_TEST

START_TEST(rocks_back_at_stop_without_repeating_events)
{
    run r;
    open_run(&r, 0);
    ds_engine_set_fuel(r.d.eng, 0.0);
    ck_assert_int_eq(ds_engine_set_stall_speed(r.d.eng, 0.0), DS_OK);
    ck_assert_int_eq(ds_engine_start(r.d.eng, 300.0), DS_OK);
    double events0 = 0;
    while (r.host < 6.0 && !(value(&r, DS_EV_MOTION) == 0.0 && r.rpm_min < 0.0))
        step(&r);
    /* turned backward (the compressed charge pushes the crank back), then
     * came to rest; the step() invariant held throughout */
    ck_assert_double_lt(r.rpm_min, 0.0);
    ck_assert_double_eq(value(&r, DS_EV_MOTION), 0.0);
    ck_assert_double_lt(value(&r, DS_EV_CRANK_ANGLE), r.theta_max);
    ds_engine_solver_stat(r.d.eng, DS_STAT_EVENTS, &events0);
    steps(&r, 200);
    double events1;
    ds_engine_solver_stat(r.d.eng, DS_STAT_EVENTS, &events1);
    ck_assert_double_eq(events1, events0); /* nothing fires at rest */
    fprintf(stderr,
            "coast-down: lowest speed %.1f rpm, at rest %.1f deg behind the highest "
            "crank angle, t = %.3f s\n",
            r.rpm_min, r.theta_max - value(&r, DS_EV_CRANK_ANGLE), r.host);
    close_run(&r);
}
END_TEST

int main(void)
{
    const testing_case cases[] = {
        {"rest_is_a_valid_state", rest_is_a_valid_state},
        {"cranks_stalls_to_rest_and_restarts", cranks_stalls_to_rest_and_restarts},
        {"rocks_back_at_stop_without_repeating_events",
         rocks_back_at_stop_without_repeating_events},
    };
    return testing_run(
        testing_suite("zero_speed", cases, sizeof cases / sizeof cases[0], 600, NULL, NULL));
}
