/* Exact slider-crank kinematics.  Equations: docs/physics/kinematics.md
 * (Heywood 1988, ch. 2).  All quantities SI, angles in rad.
 */
#include "kinematics.h"

#include <math.h>

#define DS_KIN_PI 3.14159265358979323846

void ds_crank_init(ds_crank *k, double bore, double stroke, double rod, double cr)
{
    k->bore = bore;
    k->stroke = stroke;
    k->rod = rod;
    k->cr = cr;
    k->a = 0.5 * stroke;
    k->R = rod / k->a;
    k->area = 0.25 * DS_KIN_PI * bore * bore;
    k->v_disp = k->area * stroke;
    k->v_clear = k->v_disp / (cr - 1.0);
}

void ds_crank_eval(const ds_crank *k, double theta, ds_crank_state *out)
{
    ds_crank_eval_sc(k, sin(theta), cos(theta), out);
}

void ds_crank_eval_sc(const ds_crank *k, double s, double c, ds_crank_state *out)
{
    const double s2 = s * s;
    const double R2 = k->R * k->R;
    /* r = sqrt(R^2 - sin^2): rod obliquity term, r >= sqrt(R^2 - 1) > 0 */
    const double r = sqrt(R2 - s2);
    const double r3 = r * r * r;
    const double cos2 = c * c - s2;

    out->x = k->a * (k->R + 1.0 - c - r);
    out->dx = k->a * s * (1.0 + c / r);
    out->d2x = k->a * (c + (R2 * cos2 + s2 * s2) / r3);
    out->v = k->v_clear + k->area * out->x;
    out->dv = k->area * out->dx;
}

double ds_crank_piston_velocity(const ds_crank_state *s, double omega)
{
    return omega * s->dx;
}

double ds_crank_piston_acceleration(const ds_crank_state *s, double omega, double alpha)
{
    return omega * omega * s->d2x + alpha * s->dx;
}

double ds_crank_mean_piston_speed(const ds_crank *k, double omega)
{
    /* 2 S N / 60 with N = 30 omega / pi  ->  S omega / pi */
    return k->stroke * omega / DS_KIN_PI;
}
