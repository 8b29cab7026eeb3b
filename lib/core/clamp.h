/* Counted, logged clamps.  Where a model holds a value at a limit instead
 * of failing (a gas property table's range, a turbocharger shaft floor, a
 * callback's fuel outside 0..1 g), the derivative only counts it (no I/O);
 * the component reports it after an accepted step through the context's
 * log handler, rate-limited: a message at the 1st, 2nd, 4th, 8th, ...
 * occurrence, each with the count and the farthest value, so a run of any
 * length logs at most about 60 lines per clamp. */
#ifndef DS_CORE_CLAMP_H
#define DS_CORE_CLAMP_H

#include "dieselsim/common.h"

typedef struct ds_clamp {
    long count;    /* evaluations that applied it since the run began */
    long reported; /* count at the last message */
    double worst;  /* farthest value seen from the limit */
} ds_clamp;

/* One application of the clamp to @p value (beyond its limit). */
static inline void ds_clamp_hit(ds_clamp *c, double value, double limit)
{
    if (c->count == 0 ||
        (value - limit) * (value - limit) > (c->worst - limit) * (c->worst - limit))
        c->worst = value;
    c->count++;
}

static inline void ds_clamp_reset(ds_clamp *c)
{
    c->count = c->reported = 0;
    c->worst = 0.0;
}

/* Logs "<who>: <what> <worst> <unit> held at <limit> <unit> (<count> times
 * since the start)" at DS_LOG_WARNING when the count has at least doubled
 * since the last message (limit NAN: without "held at ..."). */
struct ds_context;
void ds_clamp_report(struct ds_context *ctx, ds_clamp *c, const char *who, const char *what,
                     double limit, const char *unit);

#endif
