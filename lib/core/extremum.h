/* Running maximum and minimum of a sampled signal, refined by the vertex of
 * the parabola through the last three samples when the middle one is a
 * local extremum (accepted integration steps are a few degrees apart; the
 * parabola recovers peaks between them to second order). */
#ifndef DS_CORE_EXTREMUM_H
#define DS_CORE_EXTREMUM_H

typedef struct ds_extremum {
    double x[3], y[3]; /* the last three samples, oldest first */
    int n;
    double max, at_max, min, at_min;
} ds_extremum;

void ds_extremum_reset(ds_extremum *e);
void ds_extremum_push(ds_extremum *e, double x, double y);
/* Push without the parabola: for a caller that refines a maximum on the
 * integrator's interpolant itself (ds_extremum_offer_max). */
void ds_extremum_push_plain(ds_extremum *e, double x, double y);
/* 1 if the middle one of the last three samples is a local maximum. */
int ds_extremum_middle_is_max(const ds_extremum *e);
/* Takes (x, y) as the maximum if it is larger. */
void ds_extremum_offer_max(ds_extremum *e, double x, double y);

#endif
