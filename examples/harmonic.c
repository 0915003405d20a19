/* harmonic.c — the fundamental harmonic of the wheel's disturbance (docs/MODEL.md §7, eq. 18)
 * through a generated model of the isolated reaction wheel on the flexible spacecraft
 * (netlists/rwa_isolator_on_spacecraft.pn, emitted as rwa_sc with Omega live): prints the
 * RMS angular acceleration of the spacecraft about each axis. README.md shows the build.
 *
 *   harmonic [OMEGA_HZ [SECONDS]]      defaults: 30 Hz, 10 s
 *
 * The wheel starts at rest relative to its steady spin, so the run includes the build-up
 * of whatever the disturbance excites (at 30 Hz, the appendage modes at 30 Hz, zeta = 1e-3,
 * time constant 1 / (zeta omega) = 5.3 s). The model is advanced exactly over each step by
 * rwa_sc_discretize, the disturbance being held at its mid-step value. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "rwa_sc.h"

static const double pi = 3.14159265358979323846;
static const double dt = 1e-4;                     /* s: 300 steps per period at 30 Hz */

/* Eq. 18, fundamental only, phases 0: static imbalance Us and dynamic imbalance Ud are the
 * harmonic coefficients a1 and a4 of docs/MODEL.md §7 in SI, alpha_z = 0.2 as in the text. */
static const double Us = 7.85e-6, Ud = 3.24e-8, alpha_z = 0.2;

static void disturbance(double omega, double t, double d[5])
{
	double amp_f = Us * omega * omega, amp_t = Ud * omega * omega;
	d[0] = -amp_f * sin(omega * t);
	d[1] = amp_f * cos(omega * t);
	d[2] = alpha_z * amp_f * sin(omega * t);
	d[3] = -amp_t * sin(omega * t);
	d[4] = -amp_t * cos(omega * t);
}

/* x = Ad x + Bd u */
static void step(const double *Ad, const double *Bd, double *x, const double *u)
{
	double next[RWA_SC_NX];
	for (int i = 0; i < RWA_SC_NX; i++) {
		double sum = 0;
		for (int j = 0; j < RWA_SC_NX; j++)
			sum += Ad[i + RWA_SC_NX * j] * x[j];
		for (int j = 0; j < RWA_SC_NU; j++)
			sum += Bd[i + RWA_SC_NX * j] * u[j];
		next[i] = sum;
	}
	for (int i = 0; i < RWA_SC_NX; i++)
		x[i] = next[i];
}

int main(int argc, char **argv)
{
	double speed_hz = argc > 1 ? atof(argv[1]) : 30, seconds = argc > 2 ? atof(argv[2]) : 10;
	rwa_sc_params p;
	rwa_sc_default_params(&p);
	p.Omega = 2 * pi * speed_hz;                   /* rad/s: every parameter is in SI */
	static double Ad[RWA_SC_NX * RWA_SC_NX], Bd[RWA_SC_NX * RWA_SC_NU], work[RWA_SC_DISCRETIZE_WORK];
	if (rwa_sc_discretize(&p, dt, Ad, Bd, work)) {
		fprintf(stderr, "harmonic: the discretisation failed\n");
		return 1;
	}
	double x[RWA_SC_NX] = {0}, u[RWA_SC_NU] = {0}, y[RWA_SC_NY], sum2[3] = {0};
	long steps = lround(seconds / dt);
	for (long k = 0; k < steps; k++) {
		disturbance(p.Omega, (k + 0.5) * dt, &u[RWA_SC_INPUT_d]);
		step(Ad, Bd, x, u);
		disturbance(p.Omega, (k + 1) * dt, &u[RWA_SC_INPUT_d]);
		rwa_sc_derivatives(&p, x, u, NULL, y);     /* outputs at the end of the step */
		for (int axis = 0; axis < 3; axis++) {
			double alpha = y[RWA_SC_OUTPUT_acc_rx + axis];
			sum2[axis] += alpha * alpha;
		}
	}
	printf("eq. 18 fundamental harmonic at Omega = %g Hz (Us %g kg*m, Ud %g kg*m^2, alpha_z %g)\n",
	       speed_hz, Us, Ud, alpha_z);
	printf("%g s from rest, exact zero-order hold at dt = %g s:\n", seconds, dt);
	printf("RMS angular acceleration of the spacecraft at O_SC:\n");
	for (int axis = 0; axis < 3; axis++)
		printf("  %-7s %.9e rad/s^2\n", rwa_sc_output_names[RWA_SC_OUTPUT_acc_rx + axis],
		       sqrt(sum2[axis] / (double)steps));
	return 0;
}
