/* elements.c — element port models (docs/MODEL.md §2-4, §8) in the signal convention of
 * elements.h: direct TITOP models built from the element data, other forms by inversion. */
#include "elements.h"

#include <string.h>

#include "geom.h"

const char *const elements_dof_names[6] = {"x", "y", "z", "rx", "ry", "rz"};

/* M (column-major, ld rows) [r0.., c0..] += scale * blk (6x6 row-major, rows x cols used). */
static void add_block(double *M, int ld, int r0, int c0, const double *blk, int rows, int cols,
                      int blk_cols, double scale)
{
	for (int i = 0; i < rows; i++)
		for (int j = 0; j < cols; j++)
			M[(size_t)(c0 + j) * (size_t)ld + (size_t)(r0 + i)] += scale * blk[i * blk_cols + j];
}

static void rigid_mass_at(const Element *e, const double point[3], double out[36])
{
	double D[36] = {0}, tau[36], tauT[36], t[36];
	for (int i = 0; i < 3; i++) {
		D[i * 6 + i] = e->mass;
		for (int j = 0; j < 3; j++)
			D[(3 + i) * 6 + 3 + j] = e->inertia[i * 3 + j];
	}
	tau6(e->com, point, tau);   /* tau_{G point}: D_P = tau^T D_G tau (MODEL §0) */
	mat6_transpose(tau, tauT);
	mat6_mul(D, tau, t);
	mat6_mul(tauT, t, out);
}

static const double *port_point(const Element *e, int k)
{
	return k < e->n_ports ? e->ports[k].pos : e->com;   /* the load port sits at the CoM */
}

/* Direct model of a rigid body or flywheel at parent port a (MODEL eq. 6, generalised to any
 * number of ports; eq. 15 for the flywheel's gyroscopic states):
 *   W_a = D_a q''_a - sum_c tau_ca^T W_c (+ the gyroscopic torque),  q''_c = tau_ca q''_a. */
static int rigid_direct(const Element *e, int a, pn_ss *sys)
{
	int np = element_signal_ports(e), n = 6 * np;
	int nx = e->kind == EL_FLYWHEEL ? 2 : 0;
	int status = pn_ss_create(sys, nx, n, n);
	if (status)
		return status;
	const double *pa = port_point(e, a);
	double Da[36];
	rigid_mass_at(e, pa, Da);
	add_block(sys->D, n, 6 * a, 6 * a, Da, 6, 6, 6, 1);
	for (int c = 0; c < np; c++) {
		if (c == a)
			continue;
		double tau[36], tauT[36];
		tau6(port_point(e, c), pa, tau);   /* tau_{c a} */
		mat6_transpose(tau, tauT);
		add_block(sys->D, n, 6 * a, 6 * c, tauT, 6, 6, 6, -1);
		add_block(sys->D, n, 6 * c, 6 * a, tau, 6, 6, 6, 1);
	}
	if (nx) {   /* x1 = e1 . g, x2 = e2 . g, g = -Jz Omega n x theta' (MODEL §4, eq. 14) */
		double h = e->Jz * e->speed;
		for (int i = 0; i < 3; i++) {
			sys->B[(size_t)(6 * a + 3 + i) * 2 + 0] = h * e->e2[i];
			sys->B[(size_t)(6 * a + 3 + i) * 2 + 1] = -h * e->e1[i];
			sys->C[(size_t)0 * (size_t)n + (size_t)(6 * a + 3 + i)] = e->e1[i];
			sys->C[(size_t)1 * (size_t)n + (size_t)(6 * a + 3 + i)] = e->e2[i];
		}
	}
	return 0;
}

/* Cantilevered appendage at its root P (MODEL §8):
 *   eta'' + 2 zeta w eta' + w^2 eta = -L q''_P,  W_P = (D_P0 - L^T L) q''_P - L^T (K eta + C eta'). */
static int appendage_direct(const Element *e, pn_ss *sys)
{
	int nm = e->n_modes, nx = 2 * nm;
	int status = pn_ss_create(sys, nx, 6, 6);
	if (status)
		return status;
	double DP[36];
	rigid_mass_at(e, e->ports[0].pos, DP);
	add_block(sys->D, 6, 0, 0, DP, 6, 6, 6, 1);
	for (int m = 0; m < nm; m++) {
		const Mode *md = &e->modes[m];
		double k = md->omega * md->omega, c = 2 * md->zeta * md->omega;
		sys->A[(size_t)(nm + m) * (size_t)nx + (size_t)m] = 1;
		sys->A[(size_t)m * (size_t)nx + (size_t)(nm + m)] = -k;
		sys->A[(size_t)(nm + m) * (size_t)nx + (size_t)(nm + m)] = -c;
		for (int i = 0; i < 6; i++) {
			double l = md->participation[i];
			sys->B[(size_t)i * (size_t)nx + (size_t)(nm + m)] = -l;
			sys->C[(size_t)m * 6 + (size_t)i] = -l * k;
			sys->C[(size_t)(nm + m) * 6 + (size_t)i] = -l * c;
			for (int j = 0; j < 6; j++)
				sys->D[(size_t)j * 6 + (size_t)i] -= l * md->participation[j];
		}
	}
	return 0;
}

static void spring_kept_dofs(const Element *e, ElementForm *form)
{
	form->n_kept = 0;
	for (int i = 0; i < 6; i++) {
		int used = 0;
		for (int j = 0; j < 6; j++)
			used |= e->stiffness[i * 6 + j] != 0 || e->stiffness[j * 6 + i] != 0 ||
			        e->damping[i * 6 + j] != 0 || e->damping[j * 6 + i] != 0;
		if (used)
			form->kept_dof[form->n_kept++] = i;
	}
}

/* Massless spring-damper, free-free (MODEL eq. 10): states [dq; dq'] at G in the element's
 * axes, only on the DOFs where K or C acts (a free DOF is an unobservable integrator pair). */
static int spring_model(const Element *e, pn_ss *sys, ElementForm *form)
{
	spring_kept_dofs(e, form);
	int nk = form->n_kept, nx = 2 * nk;
	int status = pn_ss_create(sys, nx, 12, 12);
	if (status)
		return status;
	double R6[36] = {0}, R6t[36], tauGC[36], tauGP[36], TC[36], TP[36];
	for (int b = 0; b < 2; b++)
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				R6[(3 * b + i) * 6 + 3 * b + j] = e->R[i * 3 + j];
	mat6_transpose(R6, R6t);
	tau6(e->at, e->ports[1].pos, tauGC);
	tau6(e->at, e->ports[0].pos, tauGP);
	mat6_mul(R6t, tauGC, TC);   /* local dq per motion of C */
	mat6_mul(R6t, tauGP, TP);
	/* wrench on the element at each port per local force at G: tau^T R6 */
	double tGCt[36], tGPt[36], WC[36], WP[36];
	mat6_transpose(tauGC, tGCt);
	mat6_transpose(tauGP, tGPt);
	mat6_mul(tGCt, R6, WC);
	mat6_mul(tGPt, R6, WP);
	for (int s = 0; s < nk; s++) {
		int dof = form->kept_dof[s];
		sys->A[(size_t)(nk + s) * (size_t)nx + (size_t)s] = 1;
		for (int j = 0; j < 6; j++) {
			sys->B[(size_t)(6 + j) * (size_t)nx + (size_t)(nk + s)] = TC[dof * 6 + j];
			sys->B[(size_t)j * (size_t)nx + (size_t)(nk + s)] = -TP[dof * 6 + j];
		}
		for (int i = 0; i < 6; i++) {   /* f_local = K dq + C dq' on the kept DOFs */
			double kc = 0, kp = 0, cc = 0, cp = 0;
			for (int l = 0; l < 6; l++) {
				kc += WC[i * 6 + l] * e->stiffness[l * 6 + dof];
				cc += WC[i * 6 + l] * e->damping[l * 6 + dof];
				kp += WP[i * 6 + l] * e->stiffness[l * 6 + dof];
				cp += WP[i * 6 + l] * e->damping[l * 6 + dof];
			}
			sys->C[(size_t)s * 12 + (size_t)(6 + i)] = kc;
			sys->C[(size_t)(nk + s) * 12 + (size_t)(6 + i)] = cc;
			sys->C[(size_t)s * 12 + (size_t)i] = -kp;
			sys->C[(size_t)(nk + s) * 12 + (size_t)i] = -cp;
		}
	}
	return 0;
}

static int invert_port(pn_ss *sys, int port, ElementForm *form)
{
	int idx[6];
	for (int i = 0; i < 6; i++)
		idx[i] = 6 * port + i;
	pn_ss inverted;
	int status = pn_ss_invert_channels(sys, idx, idx, 6, &inverted, &form->rcond);
	pn_ss_destroy(sys);
	if (status)
		return status;
	*sys = inverted;
	form->inverted_port = port;
	return 0;
}

int elements_direct_model(const Element *e, const unsigned char *roles, pn_ss *sys, ElementForm *form,
                          int *invert_at)
{
	memset(form, 0, sizeof *form);
	form->inverted_port = -1;
	form->rcond = 1;
	*invert_at = -1;
	if (e->kind == EL_SPRING)
		return spring_model(e, sys, form);
	int np = element_signal_ports(e), parent = -1;
	for (int k = 0; k < np; k++)
		if (roles[k] == ROLE_ACC)
			parent = k;
	int direct_at = parent >= 0 ? parent : 0;
	if (parent < 0)
		*invert_at = direct_at;   /* free-free: no port takes an acceleration */
	return e->kind == EL_APPENDAGE ? appendage_direct(e, sys) : rigid_direct(e, direct_at, sys);
}

int elements_model(const Element *e, const unsigned char *roles, pn_ss *sys, ElementForm *form)
{
	int invert_at;
	int status = elements_direct_model(e, roles, sys, form, &invert_at);
	if (status || invert_at < 0)
		return status;
	return invert_port(sys, invert_at, form);
}

void elements_state_names(Arena *arena, const Element *e, const ElementForm *form, const char **names)
{
	const char *const *dof = elements_dof_names;
	switch (e->kind) {
	case EL_SPRING:
		for (int s = 0; s < form->n_kept; s++) {
			names[s] = arena_printf(arena, "%s.dq.%s", e->path, dof[form->kept_dof[s]]);
			names[form->n_kept + s] = arena_printf(arena, "%s.dqdot.%s", e->path, dof[form->kept_dof[s]]);
		}
		break;
	case EL_FLYWHEEL:
		names[0] = arena_printf(arena, "%s.x1", e->path);
		names[1] = arena_printf(arena, "%s.x2", e->path);
		break;
	case EL_APPENDAGE:
		for (int m = 0; m < e->n_modes; m++) {
			names[m] = arena_printf(arena, "%s.mode%d.eta", e->path, m + 1);
			names[e->n_modes + m] = arena_printf(arena, "%s.mode%d.etadot", e->path, m + 1);
		}
		break;
	case EL_BODY:
		break;
	}
}

int elements_source_load_map(const Netlist *net, const Source *src, int target, double *map)
{
	const Element *e = &net->elements[src->element];
	memset(map, 0, sizeof(double) * 6 * (size_t)src->channels);
	switch (src->kind) {
	case SRC_DISTURBANCE:   /* [Fx Fy Fz Tx Ty] in the wheel axes (e1, e2, n), MODEL eq. 17 */
		if (target != src->element)
			return 0;
		for (int i = 0; i < 3; i++) {
			map[0 * 6 + i] = e->e1[i];
			map[1 * 6 + i] = e->e2[i];
			map[2 * 6 + i] = e->axis[i];
			map[3 * 6 + 3 + i] = e->e1[i];
			map[4 * 6 + 3 + i] = e->e2[i];
		}
		return 1;
	case SRC_MOTOR:         /* +Tm on the wheel about its axis, -Tm on the body (Fig. 9) */
		if (target != src->element && target != src->reaction)
			return 0;
		for (int i = 0; i < 3; i++)
			map[3 + i] = (target == src->element ? 1 : -1) * e->axis[i];
		return 1;
	case SRC_LOAD: {        /* a wrench at the port point, moved to the CoM: tau_{pG}^T w */
		if (target != src->element)
			return 0;
		double tau[36];
		tau6(e->ports[src->port].pos, e->com, tau);
		for (int c = 0; c < 6; c++)
			for (int i = 0; i < 6; i++)
				map[c * 6 + i] = tau[c * 6 + i];   /* (tau^T)[i][c] = tau[c][i] */
		return 1;
	}
	}
	return 0;
}
