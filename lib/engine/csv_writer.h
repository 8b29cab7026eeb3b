/* A buffered CSV writer that formats its numbers itself: independent of
 * the host's locale (always a '.' decimal point), no printf per field, and
 * every write checked (the first failure is kept and reported). */
#ifndef DS_ENGINE_CSV_WRITER_H
#define DS_ENGINE_CSV_WRITER_H

#include <stddef.h>
#include <stdio.h>

#define DS_CSV_BUFFER 65536

typedef struct ds_csv {
    FILE *file;
    size_t used;
    int error; /* errno of the first failed write or close, 0 if none */
    char buf[DS_CSV_BUFFER];
} ds_csv;

/* Opens (truncates) path; 0 or errno. */
int ds_csv_open(ds_csv *w, const char *path);
/* Appends text as is. */
void ds_csv_text(ds_csv *w, const char *text);
/* Appends ",", unless at the start of a row, then v with @p decimals
 * (0..9) digits after the point (fewer where |v| 10^decimals would pass
 * 9e15, beyond a double's digits), rounded to nearest; "nan", "inf",
 * "-inf" for non-finite values. */
void ds_csv_number(ds_csv *w, double v, int decimals, int first);
/* Ends the row. */
void ds_csv_end_row(ds_csv *w);
/* Flushes and closes; 0 or the errno of the first failure. */
int ds_csv_close(ds_csv *w);

/* The formatting alone: writes v with @p decimals into out (at least 40
 * bytes), returns the length. */
size_t ds_format_fixed(char *out, double v, int decimals);

#endif
