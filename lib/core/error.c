#include "error.h"

#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Shortest "%.Ng" text (N >= 6) that reads back as x. */
static int shortest_g(char *out, size_t size, double x)
{
    int n = 0;
    for (int prec = 6; prec <= 17; prec++) {
        n = snprintf(out, size, "%.*g", prec, x);
        if (!isfinite(x) || strtod(out, NULL) == x)
            break;
    }
    return n;
}

/* vsnprintf with the %g rule: walks the format, passing each conversion
 * to snprintf with its argument, and formats a bare %g itself.  Handles
 * the conversions the library uses (d i u x X c s f e g p % with the
 * flags, width, precision and the l, ll, z length modifiers). */
void ds_vformat(char *buf, size_t size, const char *fmt, va_list ap)
{
    size_t len = 0;
    char spec[32];
    buf[0] = '\0';
    for (const char *p = fmt; *p != '\0' && len + 1 < size;) {
        if (*p != '%') {
            buf[len++] = *p++;
            buf[len] = '\0';
            continue;
        }
        const char *start = p++;
        while (*p != '\0' && strchr("-+ #0", *p) != NULL)
            p++;
        int star_width = 0, star_prec = 0, has_prec = 0;
        if (*p == '*') {
            star_width = 1;
            p++;
        }
        while (*p >= '0' && *p <= '9')
            p++;
        if (*p == '.') {
            has_prec = 1;
            p++;
            if (*p == '*') {
                star_prec = 1;
                p++;
            }
            while (*p >= '0' && *p <= '9')
                p++;
        }
        int lng = 0, size_t_arg = 0;
        while (*p == 'l') {
            lng++;
            p++;
        }
        if (*p == 'z') {
            size_t_arg = 1;
            p++;
        }
        char conv = *p;
        if (conv == '\0')
            break;
        p++;
        size_t speclen = (size_t)(p - start);
        if (speclen >= sizeof spec)
            speclen = sizeof spec - 1;
        memcpy(spec, start, speclen);
        spec[speclen] = '\0';
        int width = star_width ? va_arg(ap, int) : 0;
        int prec = star_prec ? va_arg(ap, int) : 0;
        char *dst = buf + len;
        size_t room = size - len;
        int n = 0;
#define DS_EMIT(value)                                                                         \
    (star_width && star_prec ? snprintf(dst, room, spec, width, prec, value)                   \
     : star_width            ? snprintf(dst, room, spec, width, value)                         \
     : star_prec             ? snprintf(dst, room, spec, prec, value)                          \
                             : snprintf(dst, room, spec, value))
        switch (conv) {
        case 'd':
        case 'i':
            if (size_t_arg)
                n = DS_EMIT(va_arg(ap, ptrdiff_t));
            else if (lng >= 2)
                n = DS_EMIT(va_arg(ap, long long));
            else if (lng == 1)
                n = DS_EMIT(va_arg(ap, long));
            else
                n = DS_EMIT(va_arg(ap, int));
            break;
        case 'u':
        case 'x':
        case 'X':
            if (size_t_arg)
                n = DS_EMIT(va_arg(ap, size_t));
            else if (lng >= 2)
                n = DS_EMIT(va_arg(ap, unsigned long long));
            else if (lng == 1)
                n = DS_EMIT(va_arg(ap, unsigned long));
            else
                n = DS_EMIT(va_arg(ap, unsigned));
            break;
        case 'c':
            n = DS_EMIT(va_arg(ap, int));
            break;
        case 's':
            n = DS_EMIT(va_arg(ap, const char *));
            break;
        case 'p':
            n = DS_EMIT(va_arg(ap, void *));
            break;
        case 'f':
        case 'e':
        case 'g': {
            double x = va_arg(ap, double);
            if (conv == 'g' && !has_prec && !star_width && speclen == 2)
                n = shortest_g(dst, room, x);
            else
                n = DS_EMIT(x);
            break;
        }
        case '%':
            n = snprintf(dst, room, "%%");
            break;
        default: /* not used by the library: copy the text */
            n = snprintf(dst, room, "%s", spec);
            break;
        }
#undef DS_EMIT
        if (n < 0)
            n = 0;
        len += (size_t)n < room ? (size_t)n : room - 1;
    }
}

void ds_format(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    ds_vformat(buf, size, fmt, ap);
    va_end(ap);
}

void ds_error_init(ds_error *e, ds_error *context)
{
    e->status = DS_OK;
    e->message[0] = '\0';
    e->context = context;
}

static void record(ds_error *e, int status)
{
    e->status = status;
    if (e->context != NULL && e->context != e) {
        e->context->status = status;
        memcpy(e->context->message, e->message, sizeof e->message);
    }
}

static int vfail(ds_error *e, int status, const char *fmt, va_list ap)
{
    ds_vformat(e->message, sizeof e->message, fmt, ap);
    record(e, status);
    return status;
}

int ds_fail(ds_error *e, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(e, status, fmt, ap);
    va_end(ap);
    return status;
}

int ds_fail_query(const ds_error *ce, int status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail((ds_error *)(uintptr_t)ce, status, fmt, ap);
    va_end(ap);
    return status;
}

int ds_ok(ds_error *e)
{
    e->status = DS_OK;
    e->message[0] = '\0';
    return DS_OK;
}

int ds_error_copy(ds_error *dst, const ds_error *src)
{
    if (dst != src) {
        memcpy(dst->message, src->message, sizeof dst->message);
        record(dst, src->status);
    }
    return src->status;
}
