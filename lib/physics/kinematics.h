/* Exact slider-crank kinematics of one cylinder.
 *
 * Angle convention: theta [rad] is the cylinder's own crank angle, 0 at a
 * top dead centre (TDC).  The relations are even in theta and 2*pi
 * periodic, so the same functions serve intake TDC (0) and firing TDC
 * (pi*2 = 4*pi/2 in the 4-stroke cycle).  Equations: docs/physics/kinematics.md.
 */
#ifndef DS_PHYSICS_KINEMATICS_H
#define DS_PHYSICS_KINEMATICS_H

typedef struct ds_crank {
    double bore;    /* B  [m] */
    double stroke;  /* S  [m] */
    double rod;     /* l  [m], centre to centre */
    double cr;      /* compression ratio r_c [-] */
    double a;       /* crank radius S/2 [m] */
    double R;       /* l/a [-] */
    double area;    /* piston area pi B^2/4 [m^2] */
    double v_disp;  /* displaced volume [m^3] */
    double v_clear; /* clearance volume V_d/(r_c-1) [m^3] */
} ds_crank;

/* Position-dependent quantities at one crank angle. */
typedef struct ds_crank_state {
    double x;   /* piston displacement from TDC [m] */
    double dx;  /* dx/dtheta [m/rad] */
    double d2x; /* d2x/dtheta2 [m/rad^2] */
    double v;   /* cylinder volume [m^3] */
    double dv;  /* dV/dtheta [m^3/rad] */
} ds_crank_state;

/* Fills the derived members from bore, stroke, rod and cr.  The caller
 * validates the inputs (positive, finite, cr > 1, rod > a). */
void ds_crank_init(ds_crank *k, double bore, double stroke, double rod, double cr);

/* Exact kinematics at theta [rad].  One sin, one cos and one sqrt. */
void ds_crank_eval(const ds_crank *k, double theta, ds_crank_state *out);
/* The same from sin(theta) and cos(theta) given (no trigonometric call). */
void ds_crank_eval_sc(const ds_crank *k, double s, double c, ds_crank_state *out);

/* Piston velocity [m/s] and acceleration [m/s^2] at speed omega [rad/s]
 * and angular acceleration alpha [rad/s^2]. */
double ds_crank_piston_velocity(const ds_crank_state *s, double omega);
double ds_crank_piston_acceleration(const ds_crank_state *s, double omega, double alpha);

/* Mean piston speed 2 S N / 60 [m/s] at omega [rad/s]. */
double ds_crank_mean_piston_speed(const ds_crank *k, double omega);

#endif
