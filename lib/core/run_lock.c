#include "run_lock.h"

int ds_run_lock_refuse(ds_error *e, const ds_run_lock *l, const char *what, const char *kind)
{
    if (!ds_run_locked(l))
        return DS_OK;
    return ds_fail(e, DS_ERR_STATE,
                   "%s is not allowed while the %s is part of a started engine "
                   "(ds_engine_stop() ends the run)",
                   what, kind);
}

int ds_run_lock_take(ds_run_lock *l, const void *owner)
{
    if (l->owner != NULL && l->owner != owner)
        return DS_ERR_STATE;
    l->owner = owner;
    return DS_OK;
}

void ds_run_lock_give(ds_run_lock *l, const void *owner)
{
    if (l->owner == owner)
        l->owner = NULL;
}

void ds_run_lock_read(ds_run_lock *l)
{
    l->readers++;
}

void ds_run_lock_unread(ds_run_lock *l)
{
    if (l->readers > 0)
        l->readers--;
}
