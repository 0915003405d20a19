/* assert_close.h — cmocka 1.1.5 has no floating-point assertion: this one is NaN-aware
 * (a NaN never passes) and prints both numbers with %.17g when it fails.
 * Passes when |a - b| <= atol + rtol * |b|. */
#ifndef PORTNET_ASSERT_CLOSE_H
#define PORTNET_ASSERT_CLOSE_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <cmocka.h>

static inline void assert_close_at(double a, double b, double rtol, double atol,
                                   const char *expr_a, const char *expr_b,
                                   const char *file, int line)
{
	double err = fabs(a - b);
	if (isnan(a) || isnan(b) || !(err <= atol + rtol * fabs(b))) {
		print_error("%s = %.17g, %s = %.17g: |diff| = %.3g > atol %.3g + rtol %.3g * |b|\n",
		            expr_a, a, expr_b, b, err, atol, rtol);
		_fail(file, line);
	}
}
#define assert_close(a, b, rtol, atol) \
	assert_close_at((a), (b), (rtol), (atol), #a, #b, __FILE__, __LINE__)

#endif
