#include "csv_writer.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

static const double pow10_table[10] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

/* Digits of an unsigned integer, most significant first. */
static size_t put_uint(char *out, uint64_t x)
{
    char rev[24];
    size_t n = 0;
    do {
        rev[n++] = (char)('0' + x % 10);
        x /= 10;
    } while (x > 0);
    for (size_t i = 0; i < n; i++)
        out[i] = rev[n - 1 - i];
    return n;
}

size_t ds_format_fixed(char *out, double v, int decimals)
{
    if (isnan(v)) {
        memcpy(out, "nan", 3);
        return 3;
    }
    if (isinf(v)) {
        memcpy(out, v < 0 ? "-inf" : "inf", v < 0 ? 4 : 3);
        return v < 0 ? 4 : 3;
    }
    size_t n = 0;
    double a = fabs(v);
    /* At most 9 decimals, and only as many as exact integers hold (below
     * 9e15): a double carries no more digits than that anyway. */
    int kept = 0;
    for (int k = 1; k <= 9 && k <= decimals && a * pow10_table[k] < 9.0e15; k++)
        kept = k;
    decimals = kept;
    if (a >= 9.0e15) { /* beyond exact integers: mantissa and exponent */
        int e10 = (int)floor(log10(a));
        double m = a / pow(10.0, e10);
        if (v < 0)
            out[n++] = '-';
        n += ds_format_fixed(out + n, m, 6);
        out[n++] = 'e';
        out[n++] = '+';
        n += put_uint(out + n, (uint64_t)e10);
        return n;
    }
    const uint64_t scale = (uint64_t)pow10_table[decimals];
    const uint64_t r = (uint64_t)llround(a * pow10_table[decimals]);
    if (v < 0 && r != 0)
        out[n++] = '-';
    n += put_uint(out + n, r / scale);
    if (decimals > 0) {
        out[n++] = '.';
        uint64_t frac = r % scale;
        for (int d = decimals - 1; d >= 0; d--) {
            out[n + (size_t)d] = (char)('0' + frac % 10);
            frac /= 10;
        }
        n += (size_t)decimals;
    }
    return n;
}

int ds_csv_open(ds_csv *w, const char *path)
{
    w->used = 0;
    w->error = 0;
    w->file = fopen(path, "w");
    return w->file == NULL ? (errno != 0 ? errno : EIO) : 0;
}

static void flush(ds_csv *w)
{
    if (w->used == 0 || w->file == NULL)
        return;
    if (w->error == 0 && fwrite(w->buf, 1, w->used, w->file) != w->used)
        w->error = errno != 0 ? errno : EIO;
    w->used = 0;
}

static void reserve(ds_csv *w, size_t n)
{
    if (w->used + n > sizeof w->buf)
        flush(w);
}

void ds_csv_text(ds_csv *w, const char *text)
{
    size_t n = strlen(text);
    if (n > sizeof w->buf) {
        flush(w);
        if (w->error == 0 && fwrite(text, 1, n, w->file) != n)
            w->error = errno != 0 ? errno : EIO;
        return;
    }
    reserve(w, n);
    memcpy(w->buf + w->used, text, n);
    w->used += n;
}

void ds_csv_number(ds_csv *w, double v, int decimals, int first)
{
    reserve(w, 48);
    if (!first)
        w->buf[w->used++] = ',';
    w->used += ds_format_fixed(w->buf + w->used, v, decimals);
}

void ds_csv_end_row(ds_csv *w)
{
    reserve(w, 1);
    w->buf[w->used++] = '\n';
}

int ds_csv_close(ds_csv *w)
{
    if (w->file == NULL)
        return w->error;
    flush(w);
    if (fclose(w->file) != 0 && w->error == 0)
        w->error = errno != 0 ? errno : EIO;
    w->file = NULL;
    return w->error;
}
