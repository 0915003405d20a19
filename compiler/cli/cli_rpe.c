/* cli_rpe.c — the RPE weighting of docs/MODEL.md eq. 21, which the nominal budget
 * (cli_pointing.c) and the worst-case one (cli_pointing_robust.c) both apply. */
#include <math.h>

#include "cli.h"

/* |W_RPE(j w)| of eq. 21: t s (t s + sqrt 12) / ((t s)^2 + 6 t s + 12). */
double cli_pointing_rpe_gain(double t_delta, double w)
{
	double x = t_delta * w;   /* t s = j x */
	double num = x * sqrt(x * x + 12);
	double re = 12 - x * x, im = 6 * x;
	return num / sqrt(re * re + im * im);
}
