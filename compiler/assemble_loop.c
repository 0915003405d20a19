/* assemble_loop.c — the loop gain of the signal side in the units it is judged in
 * (assemble_loop.h).
 *
 * The stacked system (mechanism and blocks) is closed by wiring M, from its outputs y to its
 * inputs u; the loop is well-posed when E = I - D M is invertible (docs/MODEL.md §5). Its
 * signals are in SI units of any size: a gain of 1e8 from rad to N*m and one of 0.5e-8 back
 * make a loop gain of 0.5, yet E = I - D M then has entries 1 and 1e8 and pn_ss_interconnect's
 * measure, 1 / (||E^-1|| max(1, ||D M||)), comes out 5e-17 for a loop that is as well-posed as
 * any. Changing the unit of a loop signal is a diagonal similarity of D M, which changes
 * nothing about the loop. So the outputs are scaled first, y_b = S y, by powers of two that
 * balance D M (Parlett-Reinsch, as LAPACK's dgebal without permutations): D M becomes
 * S D M S^-1 with every off-diagonal row and column of comparable size, the measure is taken
 * there, and the closed loop, P S^-1 (S Y), is the same model (powers of two are exact).
 *
 * When the loop is refused, the signals on which it fails are found: E is block triangular in
 * the order of the strongly connected components of D M's graph (an edge j -> i when
 * (D M)_ij != 0), so E is singular exactly when one component's own block is; the component
 * with the smallest measure is the loop to name. */
#include "assemble_loop.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Scales beyond 2^+-MAX_EXPONENT are not applied: they would push C and D towards overflow or
 * underflow, and a loop that needs more is not one of SI signals. */
enum { MAX_EXPONENT = 256 };

static size_t at(int n, int i, int j)
{
	return (size_t)j * (size_t)n + (size_t)i;
}

double *assemble_loop_gain(const pn_ss *s, const double *M)
{
	int ny = s->ny, nu = s->nu;
	double *DM = calloc((size_t)ny * (size_t)ny + 1, sizeof *DM);
	if (!DM)
		return NULL;
	for (int j = 0; j < ny; j++)
		for (int k = 0; k < nu; k++) {
			double m = M[at(nu, k, j)];
			if (m == 0)
				continue;
			for (int i = 0; i < ny; i++)
				DM[at(ny, i, j)] += s->D[at(ny, i, k)] * m;
		}
	return DM;
}

/* One Parlett-Reinsch step for index i (EISPACK balanc): the power of two f that brings its
 * off-diagonal column norm c f and row norm r / f together, or 1 when that gains little. */
static double step_for(double c, double r)
{
	if (c == 0 || r == 0)
		return 1;
	double f = 1, s = c + r, g = r / 2;
	while (c < g && f < 0x1p100) {
		f *= 2;
		c *= 4;
	}
	g = r * 2;
	while (c >= g && f > 0x1p-100) {
		f /= 2;
		c /= 4;
	}
	return (c + r) / f < 0.95 * s ? f : 1;
}

void assemble_loop_balance(int n, double *DM, double *d)
{
	for (int i = 0; i < n; i++)
		d[i] = 1;
	for (int sweep = 0, changed = 1; changed && sweep < 200; sweep++) {
		changed = 0;
		for (int i = 0; i < n; i++) {
			double c = 0, r = 0;
			for (int j = 0; j < n; j++)
				if (j != i) {
					c += fabs(DM[at(n, j, i)]);
					r += fabs(DM[at(n, i, j)]);
				}
			double f = step_for(c, r);
			int e;
			frexp(d[i] * f, &e);
			if (f == 1 || abs(e - 1) > MAX_EXPONENT)
				continue;
			/* D M -> S D M S^-1 with d = 1 / S: column i times f, row i over f */
			for (int j = 0; j < n; j++) {
				DM[at(n, j, i)] *= f;
				DM[at(n, i, j)] /= f;
			}
			d[i] *= f;
			changed = 1;
		}
	}
}

void assemble_loop_scale(pn_ss *s, double *M, double *P, int nz, const double *d)
{
	int nx = s->nx, nu = s->nu, ny = s->ny;
	for (int i = 0; i < ny; i++) {
		if (d[i] == 1)
			continue;
		for (int j = 0; j < nx; j++)
			s->C[at(ny, i, j)] /= d[i];
		for (int j = 0; j < nu; j++)
			s->D[at(ny, i, j)] /= d[i];
		for (int k = 0; k < nu; k++)
			M[at(nu, k, i)] *= d[i];
		for (int z = 0; z < nz; z++)
			P[at(nz, z, i)] *= d[i];
	}
}

/* ---- the failing loop ------------------------------------------------------------------- */

/* Tarjan's strongly connected components of DM's graph, without recursion: comp[i] is i's
 * component, numbered in the order they complete. Returns their number, or -1 (memory). */
static int components(int n, const double *DM, int *comp)
{
	int *index = malloc(sizeof(int) * (size_t)(4 * n + 1)), count = 0, next = 0, top = 0, depth = 0;
	if (!index)
		return -1;
	int *low = index + n, *stack = low + n, *path = stack + n;   /* path: (node) of the DFS */
	int *edge = calloc((size_t)n + 1, sizeof(int));
	if (!edge) {
		free(index);
		return -1;
	}
	for (int i = 0; i < n; i++)
		index[i] = -1, comp[i] = -1;
	for (int root = 0; root < n; root++) {
		if (index[root] >= 0)
			continue;
		path[depth++] = root;
		index[root] = low[root] = next++;
		stack[top++] = root;
		while (depth) {
			int v = path[depth - 1];
			if (edge[v] < n) {
				int w = edge[v]++;           /* an edge v -> w when (D M)_wv != 0 */
				if (w == v || DM[at(n, w, v)] == 0)
					continue;
				if (index[w] < 0) {
					index[w] = low[w] = next++;
					stack[top++] = w;
					path[depth++] = w;
				} else if (comp[w] < 0 && index[w] < low[v])
					low[v] = index[w];
				continue;
			}
			depth--;
			if (depth && low[v] < low[path[depth - 1]])
				low[path[depth - 1]] = low[v];
			if (low[v] == index[v]) {
				int w;
				do {
					w = stack[--top];
					comp[w] = count;
				} while (w != v);
				count++;
			}
		}
	}
	free(edge);
	free(index);
	return count;
}

/* pn_ss_interconnect's measure on the block of E = I - D M over the signals in idx. */
static double measure(int n, const double *DM, const int *idx, int k)
{
	double *E = malloc(sizeof *E * (size_t)k * (size_t)k), *G = malloc(sizeof *G * (size_t)k * (size_t)k);
	lapack_int *ipiv = malloc(sizeof *ipiv * (size_t)k);
	double rcond = 0;
	if (E && G && ipiv) {
		for (int b = 0; b < k; b++)
			for (int a = 0; a < k; a++) {
				G[at(k, a, b)] = DM[at(n, idx[a], idx[b])];
				E[at(k, a, b)] = (a == b) - G[at(k, a, b)];
			}
		double gain = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', k, k, G, k);
		double norm = LAPACKE_dlange(LAPACK_COL_MAJOR, '1', k, k, E, k);
		if (norm > 0 && LAPACKE_dgetrf(LAPACK_COL_MAJOR, k, k, E, k, ipiv) == 0 &&
		    LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', k, E, k, norm, &rcond) == 0)
			rcond *= norm / fmax(gain, 1);
		else
			rcond = 0;
	}
	free(E);
	free(G);
	free(ipiv);
	return rcond;
}

int assemble_loop_worst(int n, const double *DM, char *in_loop, double *worst, int *n_failing)
{
	*worst = INFINITY;
	*n_failing = 0;
	if (n <= 0)
		return -1;
	memset(in_loop, 0, (size_t)n);
	int *comp = malloc(sizeof(int) * (size_t)(2 * n + 1));
	int count = comp ? components(n, DM, comp) : -1;
	if (count < 0) {
		free(comp);
		return -1;
	}
	int *idx = comp + n, best = -1;
	for (int c = 0; c < count; c++) {
		int k = 0;
		for (int i = 0; i < n; i++)
			if (comp[i] == c)
				idx[k++] = i;
		if (k == 1 && DM[at(n, idx[0], idx[0])] == 0)
			continue;                        /* no cycle through it: its block of E is 1 */
		double m = measure(n, DM, idx, k);
		*n_failing += m < PN_RCOND_TOL;
		if (m < *worst) {
			*worst = m;
			best = c;
		}
	}
	for (int i = 0; i < n; i++)
		in_loop[i] = best >= 0 && comp[i] == best;
	free(comp);
	return best >= 0 ? 0 : -1;
}
