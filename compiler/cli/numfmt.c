/* numfmt.c — see numfmt.h.
 *
 * The fast path, for finite nonzero x and prec <= 15: with e = floor(log10 |x|) the digits
 * are N = round(|x| 10^(prec-e)), a prec+1 digit integer. s = |x| * P[prec-e] is computed in
 * long double, where P[p] is 10^p correctly rounded (strtold) to the long double format:
 * both roundings together are within 2 LDBL_EPSILON of s relative, so any s farther than
 * `slack` = 4 LDBL_EPSILON s from a tie k + 1/2 rounds as the exact product would, and any s
 * farther than slack from 10^prec and 10^(prec+1) has the right e. Closer cases (exact ties
 * among them: printf rounds those to even, on the exact decimal value) go to snprintf. On
 * x86-64 (64-bit mantissa) slack is about 2e-6 for prec 12: snprintf sees a few in a million.
 * The range of long double (1e±4931) holds every product, subnormal x included. */
#include "numfmt.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "arena.h"

enum {
	FAST_PREC = 15,          /* 10^16 < 2^63: N and the slack fit */
	P_MIN = -310,            /* 10^p for p in P_MIN .. P_MAX: prec - e for every double */
	P_MAX = 345
};

static long double powers[P_MAX - P_MIN + 1];
static pthread_once_t powers_once = PTHREAD_ONCE_INIT;

static void make_powers(void)
{
	for (int p = P_MIN; p <= P_MAX; p++) {
		char text[16];
		snprintf(text, sizeof text, "1e%d", p);
		powers[p - P_MIN] = strtold(text, NULL);
	}
}

static const uint64_t ten[FAST_PREC + 2] = {
	1ull, 10ull, 100ull, 1000ull, 10000ull, 100000ull, 1000000ull, 10000000ull, 100000000ull,
	1000000000ull, 10000000000ull, 100000000000ull, 1000000000000ull, 10000000000000ull,
	100000000000000ull, 1000000000000000ull, 10000000000000000ull
};

/* The digits N (prec+1 of them) and the decimal exponent of ax > 0; 0 when undecided. */
static int digits_of(double ax, int prec, uint64_t *digits, int *exponent)
{
	int e2;
	frexp(ax, &e2);                                   /* 2^(e2-1) <= ax < 2^e2 */
	int e = (int)floor((e2 - 1) * 0.30102999566398120);   /* floor(log10 ax), or one less */
	long double lo = (long double)ten[prec], hi = (long double)ten[prec + 1], s = 0.0L;
	for (int tries = 0; tries < 3; tries++) {
		s = (long double)ax * powers[prec - e - P_MIN];
		if (s >= hi)
			e++;
		else if (s < lo)
			e--;
		else
			break;
	}
	long double slack = 4.0L * LDBL_EPSILON * s;
	if (s < lo || s >= hi || s - lo <= slack || hi - s <= slack)
		return 0;
	/* the nearest integer (lrintl: no change of the x87 rounding mode, which a truncating
	 * conversion costs); s - n is exact, within 1/2, and a tie when it is 1/2 */
	long long nearest = llrintl(s);
	long double frac = s - (long double)nearest;
	if (0.5L - fabsl(frac) <= slack)
		return 0;
	uint64_t n = (uint64_t)nearest;
	if (n == ten[prec + 1]) {                         /* 9.99..95 rounded up to 10.0 */
		n = ten[prec];
		e++;
	}
	*digits = n;
	*exponent = e;
	return 1;
}

static int write_exp(char *buf, int negative, uint64_t n, int prec, int e)
{
	char *p = buf;
	if (negative)
		*p++ = '-';
	char d[FAST_PREC + 1] = {0};
	for (int i = prec; i >= 0; i--, n /= 10)
		d[i] = (char)('0' + n % 10);
	*p++ = d[0];
	if (prec > 0) {
		*p++ = '.';
		memcpy(p, d + 1, (size_t)prec);
		p += prec;
	}
	*p++ = 'e';
	*p++ = e < 0 ? '-' : '+';
	unsigned ae = (unsigned)(e < 0 ? -e : e);
	if (ae >= 100)
		*p++ = (char)('0' + ae / 100);
	*p++ = (char)('0' + ae / 10 % 10);
	*p++ = (char)('0' + ae % 10);
	*p = '\0';
	return (int)(p - buf);
}

static int zero(char *buf, int negative, int prec)
{
	return write_exp(buf, negative, 0, prec, 0);
}

int numfmt_e(char *buf, double x, int prec)
{
	if (prec < 0 || prec > 17)
		die("numfmt_e: precision %d", prec);
	if (LDBL_MANT_DIG >= 64 && prec <= FAST_PREC && isfinite(x)) {
		if (x == 0.0)
			return zero(buf, signbit(x) != 0, prec);
		pthread_once(&powers_once, make_powers);
		uint64_t n;
		int e;
		if (digits_of(fabs(x), prec, &n, &e))
			return write_exp(buf, signbit(x) != 0, n, prec, e);
	}
	return snprintf(buf, NUMFMT_MAX, "%.*e", prec, x);
}

/* ---- a growing buffer ---------------------------------------------------------------------- */

static void grow(NumfmtBuf *b, size_t n)
{
	size_t cap = b->cap ? 2 * b->cap : 4096;
	while (cap < b->len + n + 1)
		cap *= 2;
	char *text = realloc(b->text, cap);
	if (!text)
		die("out of memory");
	b->text = text;
	b->cap = cap;
}

void numfmt_buf_put(NumfmtBuf *b, const char *s, size_t n)
{
	if (b->len + n + 1 > b->cap)
		grow(b, n);
	memcpy(b->text + b->len, s, n);
	b->len += n;
	b->text[b->len] = '\0';
}

void numfmt_buf_e12(NumfmtBuf *b, double x)
{
	if (b->len + NUMFMT_MAX > b->cap)
		grow(b, NUMFMT_MAX);
	b->len += (size_t)numfmt_e(b->text + b->len, x, 12);
}
