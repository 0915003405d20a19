/* numfmt.h — numbers as text, fast, with the bytes printf("%.*e") writes.
 *
 * The CSV output of a sweep is a few million numbers; glibc's printf spends most of its time
 * there on the exact (multi-precision) decimal conversion and on parsing the format. numfmt_e
 * writes the same text as snprintf(buf, size, "%.*e", prec, x), byte for byte, in the C
 * locale and the default rounding mode: it rounds x * 10^(prec - e) in long double, whose
 * error it bounds, and hands the rare case it cannot decide (a value within that bound of a
 * rounding tie or of a power of ten, NaN, infinity, prec > 15, a long double no wider than
 * a double) to snprintf itself. So it is exact by construction, not by a tolerance;
 * tests/unit/test_numfmt.c checks it against snprintf on random and chosen doubles and on
 * every number of the goldens. Thread-safe (no state but a table made once). */
#ifndef PORTNET_NUMFMT_H
#define PORTNET_NUMFMT_H

#include <stddef.h>

enum { NUMFMT_MAX = 32 };   /* bytes enough for any "%.*e" numfmt_e writes (prec <= 17), NUL included */

/* x as "%.*e" with prec digits after the point into buf (NUMFMT_MAX bytes), NUL-terminated;
 * returns the length. prec 0 .. 17. */
int numfmt_e(char *buf, double x, int prec);

/* Text grown in one buffer, for rows formatted away from the FILE they go to (by a worker
 * thread, or by an MPI rank). The caller frees text with free(); a failed allocation dies. */
typedef struct {
	char *text;
	size_t len, cap;
} NumfmtBuf;

void numfmt_buf_put(NumfmtBuf *b, const char *s, size_t n);
static inline void numfmt_buf_char(NumfmtBuf *b, char c)
{
	numfmt_buf_put(b, &c, 1);
}
/* x as "%.12e" (the CSV files' number format) appended to b. */
void numfmt_buf_e12(NumfmtBuf *b, double x);

#endif
