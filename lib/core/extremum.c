#include "extremum.h"

#include <math.h>

void ds_extremum_reset(ds_extremum *e)
{
    e->n = 0;
    e->max = -INFINITY;
    e->min = INFINITY;
    e->at_max = e->at_min = NAN;
}

/* Vertex of the parabola through the three samples, if it lies between
 * the outer two; sign +1 looks for a maximum, -1 for a minimum. */
static int vertex(const ds_extremum *e, double sign, double *xv, double *yv)
{
    const double *x = e->x, *y = e->y;
    if (!(x[0] < x[1] && x[1] < x[2]))
        return 0;
    if (!(sign * (y[1] - y[0]) >= 0 && sign * (y[1] - y[2]) > 0))
        return 0;
    double d01 = (y[1] - y[0]) / (x[1] - x[0]), d12 = (y[2] - y[1]) / (x[2] - x[1]);
    double a = (d12 - d01) / (x[2] - x[0]);
    if (!(sign * a < 0))
        return 0;
    *xv = 0.5 * (x[0] + x[1]) - d01 / (2.0 * a);
    if (!(*xv > x[0] && *xv < x[2]))
        return 0;
    *yv = y[0] + d01 * (*xv - x[0]) + a * (*xv - x[0]) * (*xv - x[1]);
    return 1;
}

void ds_extremum_push_plain(ds_extremum *e, double x, double y)
{
    for (int i = 0; i < 2; i++) {
        e->x[i] = e->x[i + 1];
        e->y[i] = e->y[i + 1];
    }
    e->x[2] = x;
    e->y[2] = y;
    if (e->n < 3)
        e->n++;
    if (y > e->max) {
        e->max = y;
        e->at_max = x;
    }
    if (y < e->min) {
        e->min = y;
        e->at_min = x;
    }
}

int ds_extremum_middle_is_max(const ds_extremum *e)
{
    return e->n == 3 && e->y[1] >= e->y[0] && e->y[1] > e->y[2];
}

void ds_extremum_offer_max(ds_extremum *e, double x, double y)
{
    if (y > e->max) {
        e->max = y;
        e->at_max = x;
    }
}

void ds_extremum_push(ds_extremum *e, double x, double y)
{
    ds_extremum_push_plain(e, x, y);
    double xv, yv;
    if (e->n == 3 && vertex(e, 1.0, &xv, &yv) && yv > e->max) {
        e->max = yv;
        e->at_max = xv;
    }
    if (e->n == 3 && vertex(e, -1.0, &xv, &yv) && yv < e->min) {
        e->min = yv;
        e->at_min = xv;
    }
}
