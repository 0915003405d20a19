/* codegen_time.c — the speed of one generated model's functions against other ways to do the
 * same products (bench/bench_codegen.sh builds it once per model):
 *
 *   derivatives   the generated NAME_derivatives (nonzeros summed row by row, CSR)
 *   naive dense   dx = A x + B u, y = C x + D u over the full matrices, column by column
 *   dense rows    the same, row by row (one accumulator per row, the loop vectorises)
 *   scatter       out[row] += value * v[col] per nonzero: the generated code before issue 16
 *   banded rows   each row dense from its first to its last nonzero (a blocked form)
 *   step          NAME_step at a fixed speed; naive dense [Ad Bd; Cd Dd] for comparison
 *   new speed     NAME_step with the wheel speed changed before every call (re-interpolation)
 *   discretize    NAME_discretize at NAME_DT
 * Each figure is the fastest of 7 batches of thread CPU time, in ns per call.
 *
 * Built with -DCG_NAME=NAME -DCG_UPPER=UPPER [-DCG_PARAM=P] -include NAME.h. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define CAT_(a, b) a##_##b
#define CAT(a, b) CAT_(a, b)
#define FN(s) CAT(CG_NAME, s)
#define UP(s) CAT(CG_UPPER, s)
#define TEXT_(a) #a
#define TEXT(a) TEXT_(a)
enum { NX = UP(NX), NU = UP(NU), NY = UP(NY) };

static double A[NX * NX + 1], B[NX * NU + 1], C[NY * NX + 1], D[NY * NU + 1];
static double x[NX + 1], u[NU + 1], dx[NX + 1], y[NY + 1];
static volatile double sink;

typedef struct {
	int row, col;
	double value;
} Entry;
static Entry entries[(NX + NY) * (NX + NU) + 1];
static int n_entries, first[NX + NY + 1], last[NX + NY + 1];
static double rows[(NX + NY) * (NX + NU) + 1];   /* [A B; C D] row-major */

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);   /* the machine is shared: only our time */
	return t.tv_sec * 1e9 + t.tv_nsec;
}

static void naive_dense(void)
{
	for (int i = 0; i < NX; i++)
		dx[i] = 0;
	for (int i = 0; i < NY; i++)
		y[i] = 0;
	for (int j = 0; j < NX; j++)
		for (int i = 0; i < NX; i++)
			dx[i] += A[i + NX * j] * x[j];
	for (int j = 0; j < NU; j++)
		for (int i = 0; i < NX; i++)
			dx[i] += B[i + NX * j] * u[j];
	for (int j = 0; j < NX; j++)
		for (int i = 0; i < NY; i++)
			y[i] += C[i + NY * j] * x[j];
	for (int j = 0; j < NU; j++)
		for (int i = 0; i < NY; i++)
			y[i] += D[i + NY * j] * u[j];
}

static double v_of(int j)
{
	return j < NX ? x[j] : u[j - NX];
}

static void dense_rows(void)
{
	double v[NX + NU + 1];
	for (int j = 0; j < NX + NU; j++)
		v[j] = v_of(j);
	for (int i = 0; i < NX + NY; i++) {
		double sum = 0;
		const double *r = rows + (NX + NU) * i;
		for (int j = 0; j < NX + NU; j++)
			sum += r[j] * v[j];
		if (i < NX)
			dx[i] = sum;
		else
			y[i - NX] = sum;
	}
}

static void scatter(void)
{
	double v[NX + NU + 1], out[NX + NY + 1];
	for (int j = 0; j < NX + NU; j++)
		v[j] = v_of(j);
	for (int i = 0; i < NX + NY; i++)
		out[i] = 0;
	for (int k = 0; k < n_entries; k++)
		out[entries[k].row] += entries[k].value * v[entries[k].col];
	for (int i = 0; i < NX + NY; i++)
		if (i < NX)
			dx[i] = out[i];
		else
			y[i - NX] = out[i];
}

static void banded_rows(void)
{
	double v[NX + NU + 1];
	for (int j = 0; j < NX + NU; j++)
		v[j] = v_of(j);
	for (int i = 0; i < NX + NY; i++) {
		double sum = 0;
		const double *r = rows + (NX + NU) * i;
		for (int j = first[i]; j < last[i]; j++)
			sum += r[j] * v[j];
		if (i < NX)
			dx[i] = sum;
		else
			y[i - NX] = sum;
	}
}

static void generated(void)
{
	FN(derivatives)(NULL, x, u, dx, y);
}

#ifdef CG_DT
static FN(state) state;
static FN(params) params;
static double S[(NX + NY) * (NX + NU) + 1];

static void step(void)
{
	FN(step)(&params, &state, u, y);
}

static void naive_step(void)
{
	double v[NX + NU + 1], out[NX + NY + 1];
	for (int j = 0; j < NX; j++)
		v[j] = state.x[j];
	for (int j = 0; j < NU; j++)
		v[NX + j] = u[j];
	for (int i = 0; i < NX + NY; i++) {
		out[i] = 0;
		for (int j = 0; j < NX + NU; j++)
			out[i] += S[i + (NX + NY) * j] * v[j];   /* column-major, as a host would write it */
	}
	for (int i = 0; i < NX; i++)
		state.x[i] = out[i];
	for (int i = 0; i < NY; i++)
		y[i] = out[NX + i];
}

#ifdef CG_PARAM
static long calls;
static void new_speed(void)
{
	params.CG_PARAM = (calls++ & 1) ? params.CG_PARAM * 1.0000001 : params.CG_PARAM / 1.0000001;
	FN(step)(&params, &state, u, y);
}
#endif

static double work[UP(DISCRETIZE_WORK)], Ad[NX * NX + 1], Bd[NX * NU + 1];
static void discretize(void)
{
	FN(discretize)(NULL, UP(DT), Ad, Bd, work);
}
#endif

static double time_of(void (*f)(void), long n)
{
	double best = 1e300;
	for (int batch = 0; batch < 7; batch++) {
		double t0 = now();
		for (long k = 0; k < n; k++) {
			f();
			sink = dx[0] + y[0];
		}
		double t = (now() - t0) / n;
		best = t < best ? t : best;
	}
	return best;
}

int main(void)
{
	FN(matrices)(NULL, A, B, C, D);
	for (int i = 0; i < NX; i++)
		x[i] = 1.0 / (i + 1);
	for (int j = 0; j < NU; j++)
		u[j] = 1.0 / (j + 2);
	for (int i = 0; i < NX + NY; i++) {
		first[i] = NX + NU;
		last[i] = 0;
		for (int j = 0; j < NX + NU; j++) {
			double m = i < NX ? (j < NX ? A[i + NX * j] : B[i + NX * (j - NX)])
			                  : (j < NX ? C[i - NX + NY * j] : D[i - NX + NY * (j - NX)]);
			rows[(NX + NU) * i + j] = m;
			if (m != 0) {
				entries[n_entries++] = (Entry){i, j, m};
				first[i] = j < first[i] ? j : first[i];
				last[i] = j + 1;
			}
		}
	}
	long n = 200000;
	printf("%s: %d states, %d nonzeros of %d in [A B; C D]\n", TEXT(CG_NAME), NX, n_entries,
	       (NX + NY) * (NX + NU));
	printf("  derivatives  %8.1f ns (generated, rows)\n", time_of(generated, n));
	printf("  naive dense  %8.1f ns\n", time_of(naive_dense, n));
	printf("  dense rows   %8.1f ns\n", time_of(dense_rows, n));
	printf("  scatter      %8.1f ns (the generated code before issue 16)\n", time_of(scatter, n));
	printf("  banded rows  %8.1f ns\n", time_of(banded_rows, n));
#ifdef CG_DT
	FN(default_params)(&params);
	FN(init)(&state, x);
	FN(discrete_matrices)(NULL, S, S + NX * NX, S + NX * (NX + NU), S + NX * (NX + NU) + NY * NX);
	{   /* the four blocks as one column-major (NX + NY) x (NX + NU) */
		double Sd[(NX + NY) * (NX + NU) + 1];
		for (int j = 0; j < NX + NU; j++)
			for (int i = 0; i < NX + NY; i++)
				Sd[i + (NX + NY) * j] = i < NX ? (j < NX ? S[i + NX * j] : S[NX * NX + i + NX * (j - NX)])
				                               : (j < NX ? S[NX * (NX + NU) + i - NX + NY * j]
				                                         : S[NX * (NX + NU) + NY * NX + i - NX + NY * (j - NX)]);
		for (int i = 0; i < (NX + NY) * (NX + NU); i++)
			S[i] = Sd[i];
	}
	printf("  step         %8.1f ns (generated)\n", time_of(step, n));
	printf("  naive step   %8.1f ns (dense, column-major)\n", time_of(naive_step, n));
#ifdef CG_PARAM
	printf("  new speed    %8.1f ns (step with the speed changed every call)\n", time_of(new_speed, n / 20));
#endif
	printf("  discretize   %8.1f ns\n", time_of(discretize, 200));
#endif
	return 0;
}
