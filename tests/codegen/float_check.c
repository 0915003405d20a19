/* float_check.c — emit-c --type float against the double model of the same netlist and options
 * (docs/CODEGEN.md, "Single precision"): run.sh emits the netlist twice into one folder, as fd
 * (double) and ff (--type float), and builds this with
 *   -I DIR [-DCG_PARAM=P -DCG_OTHER=SI]
 * P being the runtime parameter, CG_OTHER a value of it inside its range away from the netlist
 * value. It checks what ff.h states:
 *   float-step         the run of ff.h's statement (x = 0, u_j[k] = sin(0.37 k + j), the
 *                      netlist's values, 2000 steps), ff_step against fd_step: the largest
 *                      error of an output relative to its largest magnitude must be at most
 *                      FF_FLOAT_ERROR (portnet measured it computing as ff_step does, and
 *                      rounded up) and at least half of it (the statement describes this
 *                      code: a bound that is not vacuous), and FF_FLOAT_ERROR below 1e-3;
 *   float-derivatives  ff_derivatives against fd_derivatives at 20 random x, u (floats, the
 *                      same values in double): each component within the header's bound
 *                      (NX + NU + 4) 2^-24 sum |M_ij v_j|, plus with P at CG_OTHER the terms of
 *                      its slope (reported as a fraction of the bound: at most 1, above 0);
 *   float-discretize   ff_discretize against fd_discretize at 1 ms: Ad and Bd relative to
 *                      each one's largest entry within FF_FLOAT_DISCRETIZE_ERROR.
 * Prints "ok|FAIL NAME measured (limit L)" per check; exit 1 on a failure. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fd.h"
#include "ff.h"

enum { NX = FD_NX, NU = FD_NU, NY = FD_NY, STEPS = 2000 };

static int failures;

static void report(const char *check, double measured, double lo, double hi)
{
	int ok = measured <= hi && measured >= lo;
	printf("%-4s %-20s %.3e (limits %.1e to %.1e)\n", ok ? "ok" : "FAIL", check, measured, lo, hi);
	failures += !ok;
}

static double step_error(void)
{
	static fd_state sd;
	static ff_state sf;
	double ud[NU + 1], yd[NY + 1], err[NY + 1] = {0}, size[NY + 1] = {0}, worst = 0;
	float uf[NU + 1], yf[NY + 1];
	fd_init(&sd, NULL);
	ff_init(&sf, NULL);
	for (long k = 0; k < STEPS; k++) {
		for (int j = 0; j < NU; j++) {
			ud[j] = sin(0.37 * (double)k + j);
			uf[j] = (float)ud[j];
		}
		if (fd_step(NULL, &sd, ud, yd) || ff_step(NULL, &sf, uf, yf))
			return INFINITY;
		for (int i = 0; i < NY; i++) {
			err[i] = fmax(err[i], fabs((double)yf[i] - yd[i]));
			size[i] = fmax(size[i], fabs(yd[i]));
		}
	}
	for (int i = 0; i < NY; i++)
		if (size[i] > 0)
			worst = fmax(worst, err[i] / size[i]);
	return worst;
}

static double uniform(unsigned long long *seed)
{
	*seed = *seed * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*seed >> 11) / 9007199254740992.0 - 0.5;
}

typedef struct {
	double A[NX * NX + 1], B[NX * NU + 1], C[NY * NX + 1], D[NY * NU + 1];
} Matrices;

/* sum over j of |M_ij v_j| for the rows of M = [A B; C D] (of m, or of (m - minus) / w when
 * minus is given: the slope), v = [x; u] */
static void magnitudes(const Matrices *m, const Matrices *minus, double w, const double *x, const double *u,
                       double *row)
{
	for (int i = 0; i < NX + NY; i++) {
		double sum = 0;
		for (int j = 0; j < NX + NU; j++) {
			int k = j < NX ? (i < NX ? i + NX * j : i - NX + NY * j) : (i < NX ? i + NX * (j - NX) : i - NX + NY * (j - NX));
			const double *M = j < NX ? (i < NX ? m->A : m->C) : (i < NX ? m->B : m->D);
			double v = M[k];
			if (minus)
				v = (v - (j < NX ? (i < NX ? minus->A : minus->C) : (i < NX ? minus->B : minus->D))[k]) / w;
			sum += fabs(v * (j < NX ? x[j] : u[j - NX]));
		}
		row[i] = sum;
	}
}

static double derivatives_ratio(int other)
{
	static Matrices at_p0, at_p;
	fd_params pd;
	ff_params pf;
	fd_default_params(&pd);
	ff_default_params(&pf);
	fd_matrices(&pd, at_p0.A, at_p0.B, at_p0.C, at_p0.D);
	double p0 = 0, w = 0;
#ifdef CG_PARAM
	p0 = pd.CG_PARAM;
	if (other) {
		pf.CG_PARAM = (float)CG_OTHER;
		pd.CG_PARAM = (double)pf.CG_PARAM;
		w = pd.CG_PARAM - p0;
		fd_matrices(&pd, at_p.A, at_p.B, at_p.C, at_p.D);
	}
#endif
	(void)other;
	const double u24 = 0x1p-24, gamma = (NX + NU + 4) * u24;
	double worst = 0, x[NX + 1], u[NU + 1], dx[NX + 1], y[NY + 1], m0[NX + NY], mp[NX + NY];
	float xf[NX + 1], uf[NU + 1], dxf[NX + 1], yf[NY + 1];
	unsigned long long seed = 11;
	for (int trial = 0; trial < 20; trial++) {
		for (int j = 0; j < NX; j++)
			x[j] = xf[j] = (float)uniform(&seed);
		for (int j = 0; j < NU; j++)
			u[j] = uf[j] = (float)uniform(&seed);
		fd_derivatives(&pd, x, u, dx, y);
		ff_derivatives(&pf, xf, uf, dxf, yf);
		magnitudes(&at_p0, NULL, 1, x, u, m0);
		for (int i = 0; i < NX + NY; i++)
			mp[i] = 0;
		if (w != 0)
			magnitudes(&at_p, &at_p0, w, x, u, mp);
		for (int i = 0; i < NX + NY; i++) {
			double bound = gamma * (m0[i] + fabs(w) * mp[i]) + u24 * fabs(p0) * mp[i];
			double diff = i < NX ? fabs((double)dxf[i] - dx[i]) : fabs((double)yf[i - NX] - y[i - NX]);
			if (bound > 0)
				worst = fmax(worst, diff / bound);
			else if (diff > 0)
				worst = INFINITY;
		}
	}
	return worst;
}

static double discretize_error(void)
{
	static double Ad[NX * NX + 1], Bd[NX * NU + 1], work[FD_DISCRETIZE_WORK];
	static float Adf[NX * NX + 1], Bdf[NX * NU + 1], workf[FF_DISCRETIZE_WORK];
	if (fd_discretize(NULL, 1e-3, Ad, Bd, work) || ff_discretize(NULL, 1e-3f, Adf, Bdf, workf))
		return INFINITY;
	double worst = 0, top = 0, err = 0;
	for (int i = 0; i < NX * NX; i++) {
		top = fmax(top, fabs(Ad[i]));
		err = fmax(err, fabs((double)Adf[i] - Ad[i]));
	}
	worst = top > 0 ? err / top : 0;
	top = err = 0;
	for (int i = 0; i < NX * NU; i++) {
		top = fmax(top, fabs(Bd[i]));
		err = fmax(err, fabs((double)Bdf[i] - Bd[i]));
	}
	return fmax(worst, top > 0 ? err / top : 0);
}

int main(void)
{
	double stated = FF_FLOAT_ERROR;
	report("float-stated", stated, 0x1p-24, 1e-3);
	report("float-step", step_error(), stated / 2, stated);
	report("float-derivatives", derivatives_ratio(0), 1e-3, 1);
#ifdef CG_PARAM
	report("float-derivatives-p", derivatives_ratio(1), 1e-3, 1);
#endif
	report("float-discretize", discretize_error(), 0, FF_FLOAT_DISCRETIZE_ERROR);
	return failures ? 1 : 0;
}
