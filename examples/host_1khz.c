/* host_1khz.c — a host of 20 lines: the isolated wheel on the flexible spacecraft at 1 kHz, from
 * rwa_sc.h alone, while the wheel spins up from 10 Hz to 50 Hz in 4 s (README.md shows the build). */
#include <math.h>
#include <stdio.h>
#include "rwa_sc.h"

int main(void)
{
	const double pi = 3.14159265358979323846, Us = 7.85e-6;   /* static imbalance, kg*m (eq. 18) */
	double u[RWA_SC_NU] = {0}, y[RWA_SC_NY], peak = 0;
	rwa_sc_params p;
	rwa_sc_state s;
	rwa_sc_default_params(&p);
	rwa_sc_init(&s, NULL);
	for (long k = 0; k < 4000; k++) {
		double t = k * RWA_SC_DT, phase = 2 * pi * (10 * t + 5 * t * t);
		p.Omega = 2 * pi * (10 + 10 * t);                         /* rad/s, the derivative of phase */
		u[RWA_SC_INPUT_d_Fx] = -Us * p.Omega * p.Omega * sin(phase);
		u[RWA_SC_INPUT_d_Fy] = Us * p.Omega * p.Omega * cos(phase);
		if (rwa_sc_step(&p, &s, u, y))
			return 1;
		peak = fmax(peak, fabs(y[RWA_SC_OUTPUT_acc_rx]));
	}
	printf("peak |acc.rx| %.9e rad/s^2 over 4 s, Omega 10 Hz to %.6g Hz\n", peak, p.Omega / (2 * pi));
	return 0;
}
