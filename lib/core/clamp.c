#include "clamp.h"

#include "context.h"

#include <math.h>

void ds_clamp_report(ds_context *ctx, ds_clamp *c, const char *who, const char *what,
                     double limit, const char *unit)
{
    if (c->count == 0 || c->count < 2 * c->reported)
        return;
    c->reported = c->count;
    if (isnan(limit)) /* a state held by the model, not a value held at a bound */
        ds_log(ctx, DS_LOG_WARNING, "%s: %s %g %s (%ld times since the start)", who, what,
               c->worst, unit, c->count);
    else
        ds_log(ctx, DS_LOG_WARNING, "%s: %s %g %s held at %g %s (%ld times since the start)",
               who, what, c->worst, unit, limit, unit, c->count);
}
