/* host_reference.c — examples/host_1khz.c's run without the interpolation: at each step the
 * exact zero-order hold at that step's wheel speed, rwa_sc_discretize afresh, and the outputs
 * from rwa_sc_derivatives. run.sh compares the two outputs (the fit's error, stated in
 * rwa_sc.h as ~1e-13 of each block, must not show at 9 digits). */
#include <math.h>
#include <stdio.h>
#include "rwa_sc.h"

static double Ad[RWA_SC_NX * RWA_SC_NX], Bd[RWA_SC_NX * RWA_SC_NU], work[RWA_SC_DISCRETIZE_WORK];

int main(void)
{
	const double pi = 3.14159265358979323846, Us = 7.85e-6;
	double u[RWA_SC_NU] = {0}, y[RWA_SC_NY], x[RWA_SC_NX] = {0}, next[RWA_SC_NX], peak = 0;
	rwa_sc_params p;
	rwa_sc_default_params(&p);
	for (long k = 0; k < 4000; k++) {
		double t = k * RWA_SC_DT, phase = 2 * pi * (10 * t + 5 * t * t);
		p.Omega = 2 * pi * (10 + 10 * t);
		u[RWA_SC_INPUT_d_Fx] = -Us * p.Omega * p.Omega * sin(phase);
		u[RWA_SC_INPUT_d_Fy] = Us * p.Omega * p.Omega * cos(phase);
		if (rwa_sc_discretize(&p, RWA_SC_DT, Ad, Bd, work))
			return 1;
		rwa_sc_derivatives(&p, x, u, NULL, y);
		for (int i = 0; i < RWA_SC_NX; i++) {
			next[i] = 0;
			for (int j = 0; j < RWA_SC_NX; j++)
				next[i] += Ad[i + RWA_SC_NX * j] * x[j];
			for (int j = 0; j < RWA_SC_NU; j++)
				next[i] += Bd[i + RWA_SC_NX * j] * u[j];
		}
		for (int i = 0; i < RWA_SC_NX; i++)
			x[i] = next[i];
		peak = fmax(peak, fabs(y[RWA_SC_OUTPUT_acc_rx]));
	}
	printf("peak |acc.rx| %.9e rad/s^2 over 4 s, Omega 10 Hz to %.6g Hz\n", peak, p.Omega / (2 * pi));
	return 0;
}
