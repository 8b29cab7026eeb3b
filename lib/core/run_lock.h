/* Which started engine's run uses a component.
 *
 * The rule (docs/architecture.md, "Run-state integrity"): from
 * ds_engine_start() until ds_engine_stop() or ds_engine_free(), every
 * component of the engine is part of a running system.  What shapes that
 * system (wiring, ports, geometry, tables, model and mode choices) is then
 * refused with DS_ERR_STATE; the inputs a host changes over time (fuel,
 * load, gears, set points, openings, prescribed boundary states, limits,
 * callbacks) stay allowed and take effect at the next advance call. */
#ifndef DS_CORE_RUN_LOCK_H
#define DS_CORE_RUN_LOCK_H

#include "error.h"

typedef struct ds_run_lock {
    const void *owner; /* the started engine that holds the component alone */
    int readers;       /* started engines that only read it (prescribed manifolds) */
} ds_run_lock;

/* 1 while any started engine uses the component. */
static inline int ds_run_locked(const ds_run_lock *l)
{
    return l->owner != NULL || l->readers > 0;
}

/* DS_OK, or DS_ERR_STATE in e: "<what> is not allowed while the <kind> is
 * part of a started engine ...". */
int ds_run_lock_refuse(ds_error *e, const ds_run_lock *l, const char *what, const char *kind);

/* Takes the component for engine @p owner: DS_OK, or DS_ERR_STATE when
 * another started engine holds it. */
int ds_run_lock_take(ds_run_lock *l, const void *owner);
/* Releases what ds_run_lock_take(l, owner) took (no-op otherwise). */
void ds_run_lock_give(ds_run_lock *l, const void *owner);
/* Read-only use by several engines. */
void ds_run_lock_read(ds_run_lock *l);
void ds_run_lock_unread(ds_run_lock *l);

#endif
