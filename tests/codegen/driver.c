/* driver.c — checks one generated model against the compiler that generated it.
 *
 * The generated NAME.c is compiled on its own with the strict C99 flags, and reached through
 * glue.c (glue.h); this driver is built once with the project's flags and linked with a
 * model's glue and object, libpncompiler and libportnet (run.sh shows the commands).
 *
 *   driver NETLIST [-s IN,OUT,DIR] [VALUE...]
 *
 * VALUEs: other values of the runtime parameter, as typed on the command line (a bare number
 * is in the param's declared unit). -s: DIR holds `portnet sweep --sigma` from input group IN
 * to output group OUT as sigma.default.csv and sigma.VALUE.csv, and `portnet export --format
 * json` as export.default.json and export.VALUE.json.
 *
 * One line per check, with the measured error and its limit (docs/CODEGEN.md says why):
 *   sizes, names     equal to the compiled model's
 *   matrices         == at the netlist's values (bit for bit: %.17g reads back exactly);
 *                    within 1e-13 of each matrix's largest entry at the other VALUEs
 *   entries          at the other VALUEs (run.sh gives the ends, the middle and one more
 *                    point of the range emit-c was given), every entry within 1e-12 of its
 *                    own largest magnitude over those VALUEs
 *   freqresp         pn_fr_eval of the generated matrices against pn_fr_eval of the
 *                    compiled model: 1e-12 relative, or 10x the runtime's own noise
 *   portnet-sweep    singular values against portnet sweep's CSV, likewise
 *   portnet-export   matrices against portnet export --format json, as for matrices
 *   derivatives      at random x, u against A x + B u (long double), within the rounding
 *                    bound of a dot product (reported as a fraction of it)
 *   discretize-ref   [Ad Bd] against a long-double Taylor exponential, in units of
 *                    u ||M|| (the exponential's own conditioning)
 *   discretize-rk4   impulse and step responses through Ad, Bd against NAME_step_rk4 at
 *                    a step 500 times smaller */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "compile.h"
#include "glue.h"
#include "portnet.h"
#include "resolve.h"
#include "units.h"

static const GeneratedModel *gm = &generated_model;
static int failures;
static int verbose;
static double *zoh_work;          /* NAME_DISCRETIZE_WORK doubles for discretize */

static void report(const char *check, const char *at, double measured, double limit)
{
	int ok = measured <= limit;
	printf("%-4s %-16s %-14s %.2e (limit %.0e)\n", ok ? "ok" : "FAIL", check, at, measured, limit);
	failures += !ok;
}

static void *alloc(size_t n)
{
	void *p = calloc(n ? n : 1, 1);
	if (!p) {
		fprintf(stderr, "driver: out of memory\n");
		exit(2);
	}
	return p;
}

static double *vector(int n) { return alloc(sizeof(double) * (size_t)n); }

static double unit_random(unsigned long long *state)
{
	*state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
	return (double)(*state >> 11) / 4503599627370496.0 - 1.0;
}

static double largest(const double *v, int n)
{
	double m = 0;
	for (int i = 0; i < n; i++)
		m = fmax(m, fabs(v[i]));
	return m;
}

/* The generated model's matrices at p (NULL: the netlist's values) as a pn_ss. */
static void generated(const void *p, pn_ss *s)
{
	if (pn_ss_create(s, gm->nx, gm->nu, gm->ny)) {
		fprintf(stderr, "driver: out of memory\n");
		exit(2);
	}
	gm->matrices(p, s->A, s->B, s->C, s->D);
}

/* ---- matrices -------------------------------------------------------------------------------- */

/* Largest |a - b| over the four matrices, each relative to its largest entry in b
 * (bitwise: 1 when any entry differs at all, 0 otherwise). */
static double matrices_error(const pn_ss *a, const pn_ss *b, int bitwise)
{
	const double *x[4] = {a->A, a->B, a->C, a->D}, *y[4] = {b->A, b->B, b->C, b->D};
	int n[4] = {b->nx * b->nx, b->nx * b->nu, b->ny * b->nx, b->ny * b->nu};
	double worst = 0;
	for (int k = 0; k < 4; k++) {
		double scale = largest(y[k], n[k]);
		for (int i = 0; i < n[k]; i++) {
			if (bitwise)
				worst = fmax(worst, x[k][i] != y[k][i]);
			else if (scale > 0)
				worst = fmax(worst, fabs(x[k][i] - y[k][i]) / scale);
		}
	}
	return worst;
}

/* Largest |a - b| over the four matrices, each entry relative to scale's entry: the largest
 * magnitude of that entry over the values the driver was given, which run.sh takes across
 * the range emit-c checked (its ends, its middle, one more): emit-c's entrywise affinity
 * promise (an entry 0 throughout counts 0). */
static double entries_error(const pn_ss *a, const pn_ss *b, const pn_ss *scale)
{
	const double *x[4] = {a->A, a->B, a->C, a->D}, *y[4] = {b->A, b->B, b->C, b->D};
	const double *z[4] = {scale->A, scale->B, scale->C, scale->D};
	int n[4] = {b->nx * b->nx, b->nx * b->nu, b->ny * b->nx, b->ny * b->nu};
	double worst = 0;
	for (int k = 0; k < 4; k++)
		for (int i = 0; i < n[k]; i++)
			if (z[k][i] > 0)
				worst = fmax(worst, fabs(x[k][i] - y[k][i]) / z[k][i]);
	return worst;
}

/* scale = max(scale, |m|) entry by entry. */
static void grow_scale(pn_ss *scale, const pn_ss *m)
{
	double *x[4] = {scale->A, scale->B, scale->C, scale->D};
	const double *y[4] = {m->A, m->B, m->C, m->D};
	int n[4] = {m->nx * m->nx, m->nx * m->nu, m->ny * m->nx, m->ny * m->nu};
	for (int k = 0; k < 4; k++)
		for (int i = 0; i < n[k]; i++)
			x[k][i] = fmax(x[k][i], fabs(y[k][i]));
}

static int names_equal(const char *const *table, const char *const *names, int n)
{
	for (int i = 0; i < n; i++)
		if (!table[i] || strcmp(table[i], names[i]))
			return 0;
	return table[n] == NULL;
}

static void check_shape(const Model *m)
{
	int same = m->sys.nx == gm->nx && m->sys.nu == gm->nu && m->sys.ny == gm->ny &&
	           names_equal(gm->state_names, m->state_names, gm->nx) &&
	           names_equal(gm->input_names, m->input_names, gm->nu) &&
	           names_equal(gm->output_names, m->output_names, gm->ny);
	report("sizes, names", "", !same, 0);
}

/* ---- derivatives ----------------------------------------------------------------------------- */

/* One row of [M1 M2] [x; u] in long double, and the dot product's rounding bound
 * (terms + 2) eps sum |terms|, the terms taken from |M(p0)| + |M(p) - M(p0)| since the
 * generated code adds the slope as a separate product away from the netlist's values. */
static double row_error(const double *M1, const double *M2, const double *N1, const double *N2, int rows,
                        int i, const double *x, const double *u, double got)
{
	long double sum = 0, bound = 0;
	int terms = 0;
	for (int j = 0; j < gm->nx + gm->nu; j++) {
		int in_x = j < gm->nx, col = in_x ? j : j - gm->nx;
		double m = (in_x ? M1 : M2)[i + rows * col], m0 = (in_x ? N1 : N2)[i + rows * col];
		double v = in_x ? x[col] : u[col];
		sum += (long double)m * v;
		bound += (fabsl((long double)m0) + fabsl((long double)m - m0)) * fabs(v);
		terms += m != 0 || m0 != 0;
	}
	double err = (double)fabsl(got - sum), limit = (terms + 2) * DBL_EPSILON * (double)bound;
	return limit > 0 ? err / limit : err > 0;
}

static void check_derivatives(const void *p, const char *at, unsigned long long *seed)
{
	pn_ss s, s0;
	generated(p, &s);
	generated(NULL, &s0);
	double *x = vector(gm->nx), *u = vector(gm->nu), *dx = vector(gm->nx), *y = vector(gm->ny);
	for (int i = 0; i < gm->nx; i++)
		x[i] = unit_random(seed);
	for (int i = 0; i < gm->nu; i++)
		u[i] = unit_random(seed);
	gm->derivatives(p, x, u, dx, y);
	double worst = 0;
	for (int i = 0; i < gm->nx; i++)
		worst = fmax(worst, row_error(s.A, s.B, s0.A, s0.B, gm->nx, i, x, u, dx[i]));
	for (int i = 0; i < gm->ny; i++)
		worst = fmax(worst, row_error(s.C, s.D, s0.C, s0.D, gm->ny, i, x, u, y[i]));
	report("derivatives", at, worst, 1);
	free(x);
	free(u);
	free(dx);
	free(y);
	pn_ss_destroy(&s);
	pn_ss_destroy(&s0);
}

/* ---- frequency response ---------------------------------------------------------------------- */

enum { FR_POINTS = 120 };

/* The limit at one frequency: 1e-12 relative, or where the runtime itself cannot resolve
 * that, 10 times its own noise there, the difference between its two algorithms (balanced
 * Hessenberg pn_fr_eval and dense LU pn_fr_dense) on the compiled model. Near the lightly
 * damped modes (zeta = 1e-3, gyroscopic coupling) both are ~ kappa eps, and two models that
 * differ by rounding (away from the netlist's values, 1e-17 relative) take different
 * rounding paths through dgebal and the Hessenberg reduction. */
static double limit_at(double noise, double scale)
{
	return fmax(1e-12, 10 * noise / scale);
}

/* |G_gen - G_ref| over FR_POINTS frequencies from 0.1 Hz to 3 kHz, each relative to
 * max |G_ref| at that frequency; the largest ratio to limit_at (pass <= 1), and in *relative
 * the largest relative difference. Points on a pole (PN_EPOLE) are skipped. */
static double freqresp_error(const pn_ss *gen, const pn_ss *ref, double *relative)
{
	pn_fr *fg, *fr;
	if (pn_fr_create(&fg, gen) || pn_fr_create(&fr, ref))
		exit(2);
	int n = gen->ny * gen->nu;
	double *G = vector(2 * n), *R = vector(2 * n), *L = vector(2 * n), worst = 0;
	*relative = 0;
	for (int k = 0; k < FR_POINTS; k++) {
		double omega = 2 * PN_PI * 0.1 * pow(3e4, k / (double)(FR_POINTS - 1));
		if (pn_fr_eval(fg, omega, G, NULL) || pn_fr_eval(fr, omega, R, NULL) || pn_fr_dense(ref, omega, L, NULL))
			continue;
		double scale = 0, err = 0, noise = 0;
		for (int i = 0; i < n; i++) {
			scale = fmax(scale, hypot(R[2 * i], R[2 * i + 1]));
			err = fmax(err, hypot(G[2 * i] - R[2 * i], G[2 * i + 1] - R[2 * i + 1]));
			noise = fmax(noise, hypot(L[2 * i] - R[2 * i], L[2 * i + 1] - R[2 * i + 1]));
		}
		if (scale > 0) {
			*relative = fmax(*relative, err / scale);
			worst = fmax(worst, err / scale / limit_at(noise, scale));
		}
	}
	free(G);
	free(R);
	free(L);
	pn_fr_destroy(fg);
	pn_fr_destroy(fr);
	return worst;
}

static const SignalGroup *group(const SignalGroup *g, int n, const char *name)
{
	for (int i = 0; i < n; i++)
		if (!strcmp(g[i].name, name))
			return &g[i];
	fprintf(stderr, "driver: no signal group '%s'\n", name);
	exit(2);
}

/* Singular values of the block (rows go, columns gi) of the ny x nu response G. */
static void block_sigma(const double *G, int ny, const SignalGroup *go, const SignalGroup *gi, double *work,
                        double *sv)
{
	for (int j = 0; j < gi->count; j++)
		for (int i = 0; i < go->count; i++)
			for (int c = 0; c < 2; c++)
				work[2 * (i + go->count * j) + c] = G[2 * (go->offset + i + ny * (gi->offset + j)) + c];
	if (pn_sigma(go->count, gi->count, work, sv))
		exit(2);
}

/* The singular values `portnet sweep --sigma` printed (freq_hz,sigma_1,...) from input group
 * in to output group out, against those of the generated matrices at the same frequencies
 * (pn_fr_eval, pn_sigma), relative to sigma_1 there. The CSV has 13 significant digits
 * (%.12e, 5e-13 relative): limit_at as for freqresp. Returns the largest ratio to it. */
static double sweep_error(const pn_ss *gen, const Model *m, const char *in, const char *out, const char *csv)
{
	const SignalGroup *gi = group(m->inputs, m->n_inputs, in), *go = group(m->outputs, m->n_outputs, out);
	FILE *fp = fopen(csv, "r");
	pn_fr *fg;
	if (!fp || pn_fr_create(&fg, gen)) {
		fprintf(stderr, "driver: cannot read %s\n", csv);
		exit(2);
	}
	int k = gi->count < go->count ? gi->count : go->count, rows = 0, n = gen->ny * gen->nu;
	double *G = vector(2 * n), *L = vector(2 * n), *work = vector(2 * n), *sv = vector(k), *sl = vector(k);
	double *printed = vector(k), worst = 0;
	char line[4096];
	if (!fgets(line, sizeof line, fp))   /* the header */
		exit(2);
	while (fgets(line, sizeof line, fp)) {
		char *c = line;
		double omega = 2 * PN_PI * strtod(c, &c);
		for (int i = 0; i < k; i++)
			printed[i] = strtod(c + 1, &c);
		if (pn_fr_eval(fg, omega, G, NULL) || pn_fr_dense(&m->sys, omega, L, NULL))
			continue;
		block_sigma(G, gen->ny, go, gi, work, sv);
		block_sigma(L, gen->ny, go, gi, work, sl);
		double err = 0, noise = 0;
		for (int i = 0; i < k; i++) {
			err = fmax(err, fabs(sv[i] - printed[i]));
			noise = fmax(noise, fabs(sl[i] - printed[i]));
		}
		if (printed[0] > 0)
			worst = fmax(worst, err / printed[0] / limit_at(noise, printed[0]));
		rows++;
	}
	fclose(fp);
	free(G);
	free(L);
	free(work);
	free(sv);
	free(sl);
	free(printed);
	pn_fr_destroy(fg);
	return rows ? worst : INFINITY;
}

/* ---- portnet export --------------------------------------------------------------------------- */

/* Reads the rows x cols matrix under "key" of `portnet export --format json` (an array of
 * rows, %.17g numbers) into M, column-major. Returns 0, or -1 if it is not there. */
static int json_matrix(const char *text, const char *key, int rows, int cols, double *M)
{
	char quoted[16];
	snprintf(quoted, sizeof quoted, "\"%s\":", key);
	const char *c = strstr(text, quoted);
	if (!c)
		return -1;
	c += strlen(quoted);
	for (int i = 0; i < rows; i++)
		for (int j = 0; j < cols; j++) {
			while (*c && !strchr("-+.0123456789", *c))
				c++;
			char *end;
			M[i + rows * j] = strtod(c, &end);
			if (end == c)
				return -1;
			c = end;
		}
	return 0;
}

static char *slurp(const char *path)
{
	FILE *fp = fopen(path, "rb");
	if (!fp) {
		fprintf(stderr, "driver: cannot read %s\n", path);
		exit(2);
	}
	size_t cap = 1 << 16, len = 0, got;
	char *text = alloc(cap + 1);
	while ((got = fread(text + len, 1, cap - len, fp)) > 0) {
		len += got;
		if (len == cap) {
			char *bigger = alloc(2 * cap + 1);
			memcpy(bigger, text, len);
			free(text);
			text = bigger;
			cap *= 2;
		}
	}
	fclose(fp);
	text[len] = '\0';
	return text;
}

/* The generated matrices against those `portnet export --format json` printed: as for
 * matrices, bit for bit at the netlist's values, within 1e-13 elsewhere. */
static double export_error(const pn_ss *gen, const char *path, int bitwise)
{
	pn_ss e;
	if (pn_ss_create(&e, gen->nx, gen->nu, gen->ny))
		exit(2);
	char *text = slurp(path);
	double err = 1;
	if (!json_matrix(text, "A", e.nx, e.nx, e.A) && !json_matrix(text, "B", e.nx, e.nu, e.B) &&
	    !json_matrix(text, "C", e.ny, e.nx, e.C) && !json_matrix(text, "D", e.ny, e.nu, e.D))
		err = matrices_error(gen, &e, bitwise);
	free(text);
	pn_ss_destroy(&e);
	return err;
}

/* ---- discretize: a reference ----------------------------------------------------------------- */

/* C = A B, n x n, long double. */
static void product(int n, const long double *A, const long double *B, long double *C)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < n; i++) {
			long double sum = 0;
			for (int l = 0; l < n; l++)
				sum += A[i + n * l] * B[l + n * j];
			C[i + n * j] = sum;
		}
}

/* Reference e^M of the full augmented matrix M = [A B; 0 0] dt: balanced by LAPACK dgebal
 * (job 'S': power-of-two scaling only, exact), then in long double a Taylor series of degree
 * 16 after scaling ||M||_1 below 1/8 (truncation below 1e-30), and squaring. Independent of
 * the generated code but for the idea of balancing. Returns the balanced ||M||_1; balance[]
 * receives the scaling D (the balanced matrix is D^-1 M D). */
static double reference_zoh(const pn_ss *s, double dt, double *Ad, double *Bd, double *balance)
{
	int n = s->nx + s->nu, nx = s->nx;
	size_t nn = (size_t)n * (size_t)n;
	double *Mb = vector((int)nn);
	long double *M = alloc(sizeof *M * nn), *E = alloc(sizeof *E * nn), *T = alloc(sizeof *T * nn);
	for (int j = 0; j < n; j++)
		for (int i = 0; i < nx; i++)
			Mb[i + n * j] = (j < nx ? s->A[i + nx * j] : s->B[i + nx * (j - nx)]) * dt;
	lapack_int ilo, ihi;
	if (n > 0 && LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', n, Mb, n, &ilo, &ihi, balance))
		exit(2);
	double norm = 0;
	for (int j = 0; j < n; j++) {
		double sum = 0;
		for (int i = 0; i < n; i++)
			sum += fabs(Mb[i + n * j]);
		norm = fmax(norm, sum);
	}
	int squarings = 0;
	while (ldexp(norm, -squarings) > 0.125)
		squarings++;
	for (size_t i = 0; i < nn; i++)
		M[i] = ldexpl(Mb[i], -squarings);
	for (int i = 0; i < n; i++)           /* E = I + M (I + M/2 (I + M/3 (...))) */
		E[i + n * i] = 1;
	for (int k = 16; k >= 1; k--) {
		product(n, M, E, T);
		for (int j = 0; j < n; j++)
			for (int i = 0; i < n; i++)
				E[i + n * j] = T[i + n * j] / k + (i == j);
	}
	for (; squarings > 0; squarings--) {
		product(n, E, E, T);
		memcpy(E, T, sizeof *E * nn);
	}
	for (int j = 0; j < n; j++)         /* e^M = D e^(D^-1 M D) D^-1 */
		for (int i = 0; i < nx; i++) {
			double v = (double)(E[i + n * j] * balance[i] / balance[j]);
			if (j < nx)
				Ad[i + nx * j] = v;
			else
				Bd[i + nx * (j - nx)] = v;
		}
	free(Mb);
	free(M);
	free(E);
	free(T);
	return norm;
}

/* Relative error of [Ad Bd] in the balanced coordinates (D^-1 [Ad Bd] D): what a backward-
 * stable exponential can promise, the exponential's relative condition number being about
 * ||M||. Returned in units of u max(1, ||M||_1), u = 2^-53. CG_VERBOSE=1 also prints the
 * errors of Ad and Bd relative to their own largest entries, in the model's coordinates. */
static double discretize_error(const void *p, double dt)
{
	pn_ss s;
	generated(p, &s);
	int nx = gm->nx, nu = gm->nu;
	double *Ad = vector(nx * nx), *Bd = vector(nx * nu), *Ar = vector(nx * nx), *Br = vector(nx * nu);
	double *d = vector(nx + nu), ratio = INFINITY;
	if (gm->discretize(p, dt, Ad, Bd, zoh_work) == 0) {
		double norm = reference_zoh(&s, dt, Ar, Br, d);
		double err = 0, size = 0, ea = 0, eb = 0;
		for (int j = 0; j < nx + nu; j++)
			for (int i = 0; i < nx; i++) {
				double r = j < nx ? Ar[i + nx * j] : Br[i + nx * (j - nx)];
				double g = j < nx ? Ad[i + nx * j] : Bd[i + nx * (j - nx)];
				err = fmax(err, fabs(g - r) * d[j] / d[i]);
				size = fmax(size, fabs(r) * d[j] / d[i]);
				if (j < nx)
					ea = fmax(ea, fabs(g - r));
				else
					eb = fmax(eb, fabs(g - r));
			}
		ratio = size > 0 ? err / size / (DBL_EPSILON / 2 * fmax(1, norm)) : err > 0;
		double sa = largest(Ar, nx * nx), sb = largest(Br, nx * nu);
		if (verbose)
			printf("     dt %-6g ||M|| %8.2e  balanced %8.2e = %5.2f u||M||  Ad %8.2e  Bd %8.2e\n", dt, norm,
			       size > 0 ? err / size : err, ratio, sa > 0 ? ea / sa : ea, sb > 0 ? eb / sb : eb);
	}
	free(Ad);
	free(Bd);
	free(Ar);
	free(Br);
	free(d);
	pn_ss_destroy(&s);
	return ratio;
}

/* ---- discretize against RK4 ------------------------------------------------------------------ */

/* z = Ad z + Bd u */
static void zoh_step(const double *Ad, const double *Bd, const double *u, double *z, double *t)
{
	int nx = gm->nx;
	for (int i = 0; i < nx; i++) {
		t[i] = 0;
		for (int j = 0; j < nx; j++)
			t[i] += Ad[i + nx * j] * z[j];
		for (int j = 0; j < gm->nu; j++)
			t[i] += Bd[i + nx * j] * u[j];
	}
	memcpy(z, t, sizeof(double) * (size_t)nx);
}

/* Outputs y = C x + D u along two responses, through Ad, Bd at step dt and through RK4 at
 * step dt / substeps: the impulse response (x0 = B u0, u = 0) and the step response (x0 = 0,
 * u = u0). Each output channel relative to its own largest value over the run (channels
 * below 1e-9 of the largest are measured against that floor). */
static double zoh_vs_rk4(const void *p, double dt, int steps, int substeps, unsigned long long *seed)
{
	pn_ss s;
	generated(p, &s);
	int nx = gm->nx, nu = gm->nu, ny = gm->ny;
	double *Ad = vector(nx * nx), *Bd = vector(nx * nu), *u0 = vector(nu), *zero_u = vector(nu);
	double *x = vector(nx), *z = vector(nx), *t = vector(nx), *yx = vector(ny), *yz = vector(ny);
	double *diff = vector(ny), *size = vector(ny), worst = 0;
	if (gm->discretize(p, dt, Ad, Bd, zoh_work))
		worst = INFINITY;
	for (int i = 0; i < nu; i++)
		u0[i] = unit_random(seed);
	for (int run = 0; run < 2 && worst == 0; run++) {
		const double *u = run ? u0 : zero_u;
		for (int i = 0; i < nx; i++) {
			x[i] = 0;
			for (int j = 0; j < nu && !run; j++)
				x[i] += s.B[i + nx * j] * u0[j];
			z[i] = x[i];
		}
		memset(diff, 0, sizeof(double) * (size_t)ny);
		memset(size, 0, sizeof(double) * (size_t)ny);
		for (int k = 1; k <= steps; k++) {
			zoh_step(Ad, Bd, u, z, t);
			for (int m = 0; m < substeps; m++)
				gm->step_rk4(p, x, u, dt / substeps);
			gm->derivatives(p, x, u, NULL, yx);
			gm->derivatives(p, z, u, NULL, yz);
			for (int i = 0; i < ny; i++) {
				diff[i] = fmax(diff[i], fabs(yx[i] - yz[i]));
				size[i] = fmax(size[i], fabs(yx[i]));
			}
		}
		double top = largest(size, ny);
		for (int i = 0; i < ny && top > 0; i++)
			worst = fmax(worst, diff[i] / fmax(size[i], 1e-9 * top));
	}
	double *arrays[] = {Ad, Bd, u0, zero_u, x, z, t, yx, yz, diff, size};
	for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
		free(arrays[i]);
	pn_ss_destroy(&s);
	return worst;
}

/* RK4's global error at step h is about T rho^5 h^4 / 120 relative (rho the spectral radius,
 * 2.4e3 rad/s for the paper's bearings): with h = 1e-6 s over T = 10 ms, 7e-12; rounding
 * over 1e4 steps adds ~1e-12. Hence 1e-10. */
static void check_discretize(const void *p, const char *at, unsigned long long *seed)
{
	static const double steps[] = {1e-6, 1e-4, 1e-3, 1e-2, 1, 10};
	double worst = 0;
	for (size_t i = 0; i < sizeof steps / sizeof steps[0]; i++)
		worst = fmax(worst, discretize_error(p, steps[i]));
	report("discretize-ref", at, worst, 20);
	report("discretize-rk4", at, zoh_vs_rk4(p, 5e-4, 20, 500, seed), 1e-10);
}

/* Statuses: -1 for a dt that is not finite, 1 for matrices that are not (a NaN parameter),
 * and then Ad left as it was. */
static void check_discretize_status(void)
{
	int nx = gm->nx, nu = gm->nu, wrong = 0;
	double *Ad = vector(nx * nx), *Bd = vector(nx * nu);
	wrong |= gm->discretize(NULL, INFINITY, Ad, Bd, zoh_work) != -1 || gm->discretize(NULL, NAN, Ad, Bd, zoh_work) != -1;
	wrong |= gm->discretize(NULL, 0, Ad, Bd, zoh_work) != -1 || gm->discretize(NULL, -1e-3, Ad, Bd, zoh_work) != -1;
	wrong |= gm->discretize(NULL, -INFINITY, Ad, Bd, zoh_work) != -1 || gm->discretize(NULL, 1e-3, Ad, Bd, NULL) != -1;
	wrong |= gm->discretize(NULL, 1e-3, NULL, Bd, zoh_work) != -1;
	if (gm->param && nx > 0) {
		void *p = alloc(gm->params_size);
		gm->default_params(p);
		gm->set_param(p, NAN);
		Ad[0] = 42;
		wrong |= gm->discretize(p, 1e-3, Ad, Bd, zoh_work) != 1 || Ad[0] != 42;
		free(p);
	}
	report("discretize-status", "", wrong, 0);
	free(Ad);
	free(Bd);
}

/* ---- the discrete model (emit-c --dt) ---------------------------------------------------------- */

typedef struct {
	double *A, *B, *C, *D;
} Discrete;

static Discrete discrete_new(void)
{
	return (Discrete){vector(gm->nx * gm->nx), vector(gm->nx * gm->nu), vector(gm->ny * gm->nx),
	                  vector(gm->ny * gm->nu)};
}

static void discrete_free(Discrete *d)
{
	free(d->A);
	free(d->B);
	free(d->C);
	free(d->D);
}

/* C (m x n) = A (m x k) B (k x n), column-major */
static void times(int m, int k, int n, const double *A, const double *B, double *C)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++) {
			double sum = 0;
			for (int l = 0; l < k; l++)
				sum += A[i + m * l] * B[l + k * j];
			C[i + m * j] = sum;
		}
}

/* Tustin from its formulas with E = (I - A dt/2)^-1 formed explicitly by LAPACK dgesv. */
static int tustin_reference(const pn_ss *s, double dt, Discrete *d)
{
	int nx = s->nx, nu = s->nu, ny = s->ny;
	double *L = vector(nx * nx), *E = vector(nx * nx), *P = vector(nx * nx), *CE = vector(ny * nx);
	lapack_int *piv = alloc(sizeof *piv * (size_t)(nx + 1));
	for (int j = 0; j < nx; j++)
		for (int i = 0; i < nx; i++) {
			L[i + nx * j] = (i == j) - s->A[i + nx * j] * dt / 2;
			P[i + nx * j] = (i == j) + s->A[i + nx * j] * dt / 2;
			E[i + nx * j] = i == j;
		}
	int status = nx && LAPACKE_dgesv(LAPACK_COL_MAJOR, nx, nx, L, nx, piv, E, nx) ? -1 : 0;
	times(nx, nx, nx, E, P, d->A);
	times(nx, nx, nu, E, s->B, d->B);
	for (int i = 0; i < nx * nu; i++)
		d->B[i] *= dt;
	times(ny, nx, nx, s->C, E, CE);
	memcpy(d->C, CE, sizeof(double) * (size_t)(ny * nx));
	times(ny, nx, nu, CE, s->B, d->D);
	for (int i = 0; i < ny * nu; i++)
		d->D[i] = s->D[i] + d->D[i] * dt / 2;
	free(L);
	free(E);
	free(P);
	free(CE);
	free(piv);
	return status;
}

/* The discrete model at p computed here: ZOH through NAME_discretize (checked against the
 * long-double reference above) with Cd = C, Dd = D; Tustin as tustin_reference. */
static int reference_discrete(const void *p, Discrete *d)
{
	pn_ss s;
	generated(p, &s);
	int status;
	if (gm->tustin)
		status = tustin_reference(&s, gm->dt, d);
	else {
		status = gm->discretize(p, gm->dt, d->A, d->B, zoh_work);
		memcpy(d->C, s.C, sizeof(double) * (size_t)(gm->ny * gm->nx));
		memcpy(d->D, s.D, sizeof(double) * (size_t)(gm->ny * gm->nu));
	}
	pn_ss_destroy(&s);
	return status;
}

/* Largest error of a against b, block by block, relative to the block's largest entry in b. */
static double discrete_error(const Discrete *a, const Discrete *b)
{
	const double *x[4] = {a->A, a->B, a->C, a->D}, *y[4] = {b->A, b->B, b->C, b->D};
	int n[4] = {gm->nx * gm->nx, gm->nx * gm->nu, gm->ny * gm->nx, gm->ny * gm->nu};
	double worst = 0;
	for (int k = 0; k < 4; k++) {
		double scale = largest(y[k], n[k]);
		for (int i = 0; i < n[k]; i++)
			worst = fmax(worst, scale > 0 ? fabs(x[k][i] - y[k][i]) / scale : fabs(x[k][i]));
	}
	return worst;
}

/* NAME_discrete_matrices at p against a fresh discretisation there. */
static double discrete_matrices_error(const void *p)
{
	Discrete got = discrete_new(), want = discrete_new();
	double err = INFINITY;
	if (gm->discrete_matrices(p, got.A, got.B, got.C, got.D) == 0 && reference_discrete(p, &want) == 0)
		err = discrete_error(&got, &want);
	discrete_free(&got);
	discrete_free(&want);
	return err;
}

/* 30 steps of NAME_step (keep: without NAME_init first) from a random state with random inputs against the products with
 * NAME_discrete_matrices written out here: x and y, relative to the largest of each. */
static double step_error(const void *p, void *state, int keep, unsigned long long *seed)
{
	int nx = gm->nx, nu = gm->nu, ny = gm->ny;
	Discrete d = discrete_new();
	double *x = vector(nx + 1), *u = vector(nu + 1), *y = vector(ny + 1), *yr = vector(ny + 1), *t = vector(nx + 1);
	double ex = 0, sx = 0, ey = 0, sy = 0;
	for (int i = 0; i < nx; i++)
		x[i] = unit_random(seed);
	if (keep)   /* the state as the last step left it: S must follow p on its own */
		memcpy(gm->state_x(state), x, sizeof(double) * (size_t)nx);
	else
		gm->init(state, x);
	int bad = gm->discrete_matrices(p, d.A, d.B, d.C, d.D);
	for (int k = 0; k < 30 && !bad; k++) {
		for (int j = 0; j < nu; j++)
			u[j] = unit_random(seed);
		bad |= gm->step(p, state, u, y);
		times(ny, nx, 1, d.C, x, yr);
		for (int i = 0; i < ny; i++)
			for (int j = 0; j < nu; j++)
				yr[i] += d.D[i + ny * j] * u[j];
		zoh_step(d.A, d.B, u, x, t);
		const double *xs = gm->state_x(state);
		for (int i = 0; i < nx; i++) {
			ex = fmax(ex, fabs(xs[i] - x[i]));
			sx = fmax(sx, fabs(x[i]));
		}
		for (int i = 0; i < ny; i++) {
			ey = fmax(ey, fabs(y[i] - yr[i]));
			sy = fmax(sy, fabs(yr[i]));
		}
	}
	discrete_free(&d);
	double *arrays[] = {x, u, y, yr, t};
	for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
		free(arrays[i]);
	return bad ? INFINITY : fmax(sx > 0 ? ex / sx : ex, sy > 0 ? ey / sy : ey);
}

/* Tustin's transfer function is the continuous one at s = (2/dt)(z - 1)/(z + 1): at
 * z = e^(j w dt), Cd (zI - Ad)^-1 Bd + Dd against G(j (2/dt) tan(w dt/2)) (pn_fr_eval), at
 * 40 frequencies up to 0.45 of Nyquist, relative to max |G| there. */
static double tustin_response(const void *p)
{
	int nx = gm->nx, nu = gm->nu, ny = gm->ny;
	pn_ss s;
	pn_fr *fr;
	generated(p, &s);
	Discrete d = discrete_new();
	if (gm->discrete_matrices(p, d.A, d.B, d.C, d.D) || pn_fr_create(&fr, &s))
		exit(2);
	lapack_complex_double *M = alloc(sizeof *M * (size_t)(nx * nx + 1)), *R = alloc(sizeof *R * (size_t)(nx * nu + 1));
	lapack_int *piv = alloc(sizeof *piv * (size_t)(nx + 1));
	double *G = vector(2 * ny * nu), worst = 0;
	for (int k = 0; k < 40; k++) {
		double w = 2 * PN_PI * pow(10, k / 39.0 * log10(0.45 * 0.5 / gm->dt));   /* 1 Hz to 0.45 Nyquist */
		double complex z = cexp(I * w * gm->dt);
		if (pn_fr_eval(fr, 2 / gm->dt * tan(w * gm->dt / 2), G, NULL))
			continue;
		for (int j = 0; j < nx; j++)
			for (int i = 0; i < nx; i++)
				M[i + nx * j] = (i == j) * z - d.A[i + nx * j];
		for (int i = 0; i < nx * nu; i++)
			R[i] = d.B[i];
		if (nx && LAPACKE_zgesv(LAPACK_COL_MAJOR, nx, nu, M, nx, piv, R, nx))
			continue;
		double scale = 0, err = 0;
		for (int j = 0; j < nu; j++)
			for (int i = 0; i < ny; i++) {
				double complex h = d.D[i + ny * j];
				for (int l = 0; l < nx; l++)
					h += d.C[i + ny * l] * R[l + nx * j];
				double complex g = G[2 * (i + ny * j)] + I * G[2 * (i + ny * j) + 1];
				scale = fmax(scale, cabs(g));
				err = fmax(err, cabs(h - g));
			}
		worst = fmax(worst, scale > 0 ? err / scale : err);
	}
	free(M);
	free(R);
	free(piv);
	free(G);
	discrete_free(&d);
	pn_fr_destroy(fr);
	pn_ss_destroy(&s);
	return worst;
}

/* At p: the matrices step uses against a fresh discretisation; with a runtime parameter also
 * at 40 random values across its declared range (the interpolation: limit EMIT_C_FIT_TOL,
 * what the compiler targets) and outside it (-1, the state untouched); steps against the
 * products written out; Tustin's transfer function. */
static void check_step(const void *p, const char *at, unsigned long long *seed)
{
	if (!gm->step)
		return;
	void *state = alloc(gm->state_size);
	report("discrete-S", at, discrete_matrices_error(p), gm->param ? 1e-12 : 1e-13);
	report("step", at, step_error(p, state, 0, seed), 1e-13);
	if (gm->tustin)
		report("tustin-response", at, tustin_response(p), 1e-9);
	if (gm->param && p) {
		void *q = alloc(gm->params_size);
		memcpy(q, p, gm->params_size);
		double worst = 0;
		for (int k = 0; k < 40; k++) {
			double v = gm->range[0] + (gm->range[1] - gm->range[0]) * (unit_random(seed) + 1) / 2;
			gm->set_param(q, k == 0 ? gm->range[0] : k == 1 ? gm->range[1] : v);
			worst = fmax(worst, discrete_matrices_error(q));
		}
		report("fit-in-range", at, worst, 1e-12);
		report("step-new-speed", at, step_error(q, state, 1, seed), 1e-13);
		double x0 = gm->nx ? gm->state_x(state)[0] : 0, *u = vector(gm->nu + 1), *y = vector(gm->ny + 1);
		int wrong = 0;
		const double outside[3] = {gm->range[1] * (1 + 1e-9) + 1e-9, gm->range[0] - 1 - fabs(gm->range[0]), NAN};
		for (int k = 0; k < 3; k++) {
			gm->set_param(q, outside[k]);
			wrong |= gm->step(q, state, u, y) != -1 || (gm->nx && gm->state_x(state)[0] != x0);
			wrong |= gm->discrete_matrices(q, zoh_work, zoh_work, zoh_work, zoh_work) != -1;
		}
		report("step-out-of-range", at, wrong, 0);
		free(q);
		free(u);
		free(y);
	}
	free(state);
}

/* ---- main ------------------------------------------------------------------------------------ */

typedef struct {              /* -s IN,OUT,DIR: portnet sweep and export output to check */
	char in[64], out[64];
	const char *dir;
} SweepFiles;

static void check_at(const void *p, const char *at, const char *label, const Model *m, const pn_ss *scale,
                     const SweepFiles *sweep, unsigned long long *seed)
{
	pn_ss s;
	int bitwise = scale == NULL;
	generated(p, &s);
	report("matrices", at, matrices_error(&s, &m->sys, bitwise), bitwise ? 0 : 1e-13);
	if (!bitwise)
		report("entries", at, entries_error(&s, &m->sys, scale), 1e-12);
	double relative, ratio = freqresp_error(&s, &m->sys, &relative);
	if (verbose)
		printf("     freqresp: largest relative difference %.2e\n", relative);
	report("freqresp", at, ratio, 1);
	if (sweep->dir) {
		char csv[4096];
		snprintf(csv, sizeof csv, "%s/sigma.%s.csv", sweep->dir, label);
		report("portnet-sweep", at, sweep_error(&s, m, sweep->in, sweep->out, csv), 1);
		snprintf(csv, sizeof csv, "%s/export.%s.json", sweep->dir, label);
		report("portnet-export", at, export_error(&s, csv, bitwise), bitwise ? 0 : 1e-13);
	}
	pn_ss_destroy(&s);
	check_derivatives(p, at, seed);
	check_discretize(p, at, seed);
	check_step(p, at, seed);
}

static int parse_sweep(const char *spec, SweepFiles *sweep)
{
	const char *c1 = strchr(spec, ','), *c2 = c1 ? strchr(c1 + 1, ',') : NULL;
	if (!c2 || c1 - spec >= 64 || c2 - c1 > 64)
		return -1;
	snprintf(sweep->in, sizeof sweep->in, "%.*s", (int)(c1 - spec), spec);
	snprintf(sweep->out, sizeof sweep->out, "%.*s", (int)(c2 - c1 - 1), c1 + 1);
	sweep->dir = c2 + 1;
	return 0;
}

/* The other values of the runtime parameter, each against the model compiled there. */
static int check_values(Arena *arena, Diag *diag, const char *netlist, char **values, int n,
                        const SweepFiles *sweep, unsigned long long *seed)
{
	Netlist net;
	if (n == 0)
		return 0;
	if (!gm->param || resolve_file(arena, diag, netlist, NULL, 0, &net))
		return -1;
	const Param *param = NULL;
	for (int i = 0; i < net.n_params; i++)
		if (!strcmp(net.params[i].name, gm->param))
			param = &net.params[i];
	if (!param)
		return -1;
	Model *m = alloc(sizeof *m * (size_t)n);
	double *si = alloc(sizeof *si * (size_t)n);
	pn_ss scale;
	int status = 0, compiled = 0;
	for (; compiled < n; compiled++) {
		ParamOverride ov = {gm->param, values[compiled]};
		if (resolve_param_text(arena, diag, param, values[compiled], &si[compiled]) ||
		    compile_file(arena, diag, netlist, &ov, 1, &m[compiled])) {
			status = -1;
			break;
		}
	}
	if (!status && pn_ss_create(&scale, m[0].sys.nx, m[0].sys.nu, m[0].sys.ny))
		exit(2);
	for (int a = 0; a < n && !status; a++)
		grow_scale(&scale, &m[a].sys);
	void *p = alloc(gm->params_size);
	for (int a = 0; a < n && !status; a++) {
		gm->default_params(p);
		gm->set_param(p, si[a]);
		check_at(p, arena_printf(arena, "%s=%s", gm->param, values[a]), values[a], &m[a], &scale, sweep, seed);
	}
	if (!status)
		pn_ss_destroy(&scale);
	for (int a = 0; a < compiled; a++)
		model_free(&m[a]);
	free(p);
	free(m);
	free(si);
	return status ? -1 : 0;
}

int main(int argc, char **argv)
{
	SweepFiles sweep = {"", "", NULL};
	int first = 2;
	if (argc > 3 && !strcmp(argv[2], "-s")) {
		if (parse_sweep(argv[3], &sweep))
			argc = 0;
		first = 4;
	}
	if (argc < 2) {
		fprintf(stderr, "usage: driver NETLIST [-s IN,OUT,DIR] [VALUE...]\n");
		return 2;
	}
	verbose = getenv("CG_VERBOSE") != NULL;
	zoh_work = vector(gm->discretize_work);
	Arena arena;
	Diag diag;
	arena_init(&arena);
	diag_init(&diag, stderr);
	unsigned long long seed = 12345;
	Model m;
	if (compile_file(&arena, &diag, argv[1], NULL, 0, &m))
		return 2;
	check_shape(&m);
	check_discretize_status();
	pn_ss s;
	generated(NULL, &s);
	report("matrices", "p = NULL", matrices_error(&s, &m.sys, 1), 0);
	pn_ss_destroy(&s);
	void *p = alloc(gm->params_size);
	gm->default_params(p);
	check_at(p, "defaults", "default", &m, NULL, &sweep, &seed);
	free(p);
	model_free(&m);
	int status = check_values(&arena, &diag, argv[1], argv + first, argc - first, &sweep, &seed);
	diag_free(&diag);
	arena_free(&arena);
	return status ? 2 : failures ? 1 : 0;
}
