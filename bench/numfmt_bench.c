/* numfmt_bench.c — the CSV number format ("%.12e") by snprintf and by numfmt_e, on the same
 * million doubles of a sweep's magnitudes (1e-12 .. 1e3, random mantissas), in one run:
 * ns per number each and the ratio. The outputs are compared too (they must be equal). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "numfmt.h"

enum { N = 1000000 };

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(void)
{
	double *x = malloc(sizeof(double) * N);
	uint64_t s = 88172645463325252ull;
	for (int i = 0; i < N; i++) {
		s ^= s << 13, s ^= s >> 7, s ^= s << 17;
		x[i] = (1.0 + (double)(s >> 11) / 1e15) * pow(10.0, (double)(int)(s % 16) - 12.0);
	}
	char a[64], b[NUMFMT_MAX];
	size_t sum = 0;
	double t0 = now();
	for (int i = 0; i < N; i++)
		sum += (size_t)snprintf(a, sizeof a, "%.12e", x[i]);
	double t1 = now();
	for (int i = 0; i < N; i++)
		sum += (size_t)numfmt_e(b, x[i], 12);
	double t2 = now();
	int differ = 0;
	for (int i = 0; i < N; i++) {
		snprintf(a, sizeof a, "%.12e", x[i]);
		numfmt_e(b, x[i], 12);
		differ += strcmp(a, b) != 0;
	}
	printf("%%.12e of %d doubles: snprintf %6.1f ns/number, numfmt_e %6.1f ns/number: %.1fx faster, %d differ (%zu bytes)\n",
	       N, 1e9 * (t1 - t0) / N, 1e9 * (t2 - t1) / N, (t1 - t0) / (t2 - t1), differ, sum / 2);
	free(x);
	return differ != 0;
}
