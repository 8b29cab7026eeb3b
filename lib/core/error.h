/* Per-handle error state and the helpers every public function uses to
 * validate its arguments and report what was wrong.
 *
 * Rule (include/dieselsim/common.h): a failed call on a handle records its
 * status and message in the handle and in the handle's context; a
 * successful mutating call clears the handle's message; a successful query
 * leaves it, so the message of a failed run can still be read after
 * querying the state it left. */
#ifndef DS_CORE_ERROR_H
#define DS_CORE_ERROR_H

#include "dieselsim/common.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>

#define DS_ERROR_MESSAGE_MAX 256

typedef struct ds_error {
    int status;
    char message[DS_ERROR_MESSAGE_MAX];
    /* The owning context's error, which every failure is copied into
     * (NULL for internal error slots and for the context itself). */
    struct ds_error *context;
} ds_error;

/* Clears e and ties it to a context's error slot (may be NULL). */
void ds_error_init(ds_error *e, ds_error *context);

/* Record status and a printf-style message in e (and its context);
 * returns status so that callers can write
 * `return ds_fail(&x->err, DS_ERR_INVALID, "...")`.  Conversions as
 * printf's, except that a %g without a precision prints the shortest text
 * of at least 6 significant digits that reads back as the same double, so
 * a value never looks equal to the bound it broke. */
int ds_fail(ds_error *e, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ds_fail for a query that takes a const handle: the error slot is
 * bookkeeping, not part of the object's value (every handle is allocated
 * by the library, never defined const, so writing it is well defined). */
int ds_fail_query(const ds_error *e, int status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clear e (successful call). Returns DS_OK. */
int ds_ok(ds_error *e);

/* Copy the status and message of src into dst (and dst's context), e.g. a
 * component's failure into the object that drove it. Returns src->status. */
int ds_error_copy(ds_error *dst, const ds_error *src);

/* Formats like vsnprintf with the %g rule of ds_fail. */
void ds_vformat(char *buf, size_t size, const char *fmt, va_list ap);
void ds_format(char *buf, size_t size, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Finite and within [lo, hi]. */
static inline int ds_in_range(double x, double lo, double hi)
{
    return isfinite(x) && x >= lo && x <= hi;
}

#endif
