/* oracle.c — the hand-written second-order reference model (contract in oracle.h).
 *
 * Recipe (Lagrange, small motions about the nominal spin):
 *   1. choose generalised coordinates q = [q_O; eta; dq_S; dq_B] (oracle.h);
 *   2. write each body's 6-DOF motion at its CoM as a linear map of q by rigid transport
 *      (docs/MODEL.md §0: q_X = tau_XY q_Y), inverting the definitions of the relative motions;
 *   3. M = sum of map' D_G map over the rigid bodies, plus the Craig-Bampton spacecraft block;
 *      K and C are the spring and damper matrices on their own relative coordinates;
 *      G = map' G_w map from the wheel's w x h; B = map' (applied wrench) by virtual work.
 * Nothing here knows about ports, channels or causality. */
#include "oracle.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdbool.h>
#include <string.h>

/* ---- Data: docs/MODEL.md §11 (Table 1, geometry) and §12 (spacecraft) ------------------- */

typedef struct {
	double mass;
	double inertia[3];   /* principal moments at the CoM, SC axes (all data is diagonal) */
	double com[3];       /* position of the CoM */
} RigidBody;

typedef struct {        /* diagonal of a 6-DOF spring or damper: [t t t r r spin] */
	double translation, rotation, spin;
} DiagonalRates;

typedef struct {
	DiagonalRates stiffness, damping;
} SpringDamper;

typedef struct {
	double root[3];                 /* cantilever point on the hub, hub frame */
	RigidBody body;
	double freq_hz[3];
	double participation[3][6];     /* one row l per mode, at the root */
} Appendage;

enum { MODES_PER_APPENDAGE = 3, APPENDAGES = 3 };

static const double wheel_mass = 5.9, wheel_jr = 63e-3, wheel_jz = 75e-3;
static const RigidBody plate = {2.02, {31.6e-3, 31.6e-3, 128.9e-3}, {0, 0, 0}};
static const double pi = 3.14159265358979323846;

/* §11: bearing spin axis free; isolator kθz, cθz are twice Table 1's values (§6). */
static const SpringDamper bearing = {{7.861e6, 3.7e4, 0.0}, {40.0, 0.1884, 0.0}};
static const SpringDamper isolator = {{1.013e5, 2.026e3, 4.052e3}, {512.0, 10.24, 20.48}};

/* §11 geometry: heights along z above the plate CoM Op. */
static const double height_wheel = 0.0694;      /* Ow */
static const double height_bearing = 0.0094;    /* B  */
static const double height_isolator = -0.042;   /* S  */
static const double height_base = -0.0918;      /* Ok */

/* §12: hub frame origin at the hub CoM; O_SC is the rigid CoM of hub + appendages. */
static const RigidBody spacecraft_hub = {5160.0, {25541.0, 26514.0, 11997.0}, {0, 0, 0}};
static const double spacecraft_reference[3] = {0.012056662226080303, 0.0, 0.011916819165461896};
static const double modal_damping = 0.001;

static const Appendage appendages[APPENDAGES] = {
	{{0, 1.7901539494665526, 0},
	 {31.0, {484.5, 13.5, 498.0}, {0, 8.637569284773267, 0}},
	 {0.6, 8.0, 30.0},
	 {{0, 0, 4.35951359385974, 43.3727298577002, 0, 0},
	  {4.35951359385974, 0, 0, 0, 0, -43.3727298577002},
	  {0, 0, 0, 0, 3.3079733725307525, 0}}},
	{{0, -1.7901539494665526, 0},
	 {31.0, {484.5, 13.5, 498.0}, {0, -8.637569284773267, 0}},
	 {0.6, 8.0, 30.0},
	 {{0, 0, 4.35951359385974, -43.3727298577002, 0, 0},
	  {4.35951359385974, 0, 0, 0, 0, 43.3727298577002},
	  {0, 0, 0, 0, -3.3079733725307525, 0}}},
	{{0, 0, 3.412443031298906},
	 {18.3, {16.41, 72.71, 73.04}, {3.4524878176682305, 0, 3.412443031298906}},
	 {1.87, 3.72, 30.0},
	 {{0, 0, 3.349521225216138, 0, -16.80223052578836, 0},
	  {0, 3.349521225216138, 0, 0, 0, 16.80223052578836},
	  {0, 0, 0, 3.647114611383375, 0, 0}}},
};

static const RigidBody test_hub = {ORACLE_TEST_HUB_MASS,
                                   {ORACLE_TEST_HUB_JX, ORACLE_TEST_HUB_JY, ORACLE_TEST_HUB_JZ},
                                   {0, 0, 0}};

/* ---- Small dense algebra, column-major ------------------------------------------------ */

/* C (m x n) = op(A) B, op(A) m x k: A is stored m x k, or k x m when transposed. */
static void matmul(int m, int k, int n, const double *A, bool transpose_a, const double *B,
                   double *C)
{
	for (int j = 0; j < n; j++)
		for (int i = 0; i < m; i++) {
			double sum = 0.0;
			for (int l = 0; l < k; l++)
				sum += (transpose_a ? A[l + i * k] : A[i + l * m]) * B[l + j * k];
			C[i + j * m] = sum;
		}
}

/* M (n x n) += T' D T with T 6 x n and D 6 x 6: a 6-DOF quantity expressed in q. */
static void add_congruence(int n, double *M, const double *T, const double *D)
{
	double DT[6 * ORACLE_MAX_DOF], TtDT[ORACLE_MAX_DOF * ORACLE_MAX_DOF];
	matmul(6, 6, n, D, false, T, DT);
	matmul(n, 6, n, T, true, DT, TtDT);
	for (int i = 0; i < n * n; i++)
		M[i] += TtDT[i];
}

/* tau_XY = [I [XY]x; 0 I], XY = r_Y - r_X: q_X = tau_XY q_Y (docs/MODEL.md §0, eq. 4). */
static void transport(const double r_x[3], const double r_y[3], double tau[36])
{
	double v[3] = {r_y[0] - r_x[0], r_y[1] - r_x[1], r_y[2] - r_x[2]};
	memset(tau, 0, 36 * sizeof *tau);
	for (int i = 0; i < 6; i++)
		tau[i + 6 * i] = 1.0;
	/* upper-right block [v]x: rows 0..2, columns 3..5 */
	tau[1 + 6 * 3] = v[2];
	tau[2 + 6 * 3] = -v[1];
	tau[0 + 6 * 4] = -v[2];
	tau[2 + 6 * 4] = v[0];
	tau[0 + 6 * 5] = v[1];
	tau[1 + 6 * 5] = -v[0];
}

/* out (6 x n) = tau_XY map, the motion at X of the body whose motion at Y is map. */
static void transport_map(int n, const double r_x[3], const double r_y[3], const double *map,
                          double *out)
{
	double tau[36];
	transport(r_x, r_y, tau);
	matmul(6, 6, n, tau, false, map, out);
}

/* D_G = blkdiag(m I3, J_G) (docs/MODEL.md §0, eq. 3). */
static void rigid_mass_at_com(const RigidBody *body, double D[36])
{
	memset(D, 0, 36 * sizeof *D);
	for (int i = 0; i < 3; i++) {
		D[i + 6 * i] = body->mass;
		D[(i + 3) + 6 * (i + 3)] = body->inertia[i];
	}
}

/* ---- Configuration: coordinates and geometry ------------------------------------------ */

typedef enum { HUB_NONE, HUB_SPACECRAFT, HUB_TEST } HubKind;

typedef struct {
	HubKind hub;
	bool isolated;
	double r_O[3];                     /* hub reference point = RWA port (clamp when no hub) */
	double r_Ok[3], r_S[3], r_Op[3], r_B[3], r_Ow[3];
} Geometry;

typedef struct {                       /* 6-DOF motions as maps of q (6 x n each) */
	double hub[6 * ORACLE_MAX_DOF];    /* q_O, zero when clamped */
	double plate[6 * ORACLE_MAX_DOF];  /* q_Op, plate CoM */
	double wheel[6 * ORACLE_MAX_DOF];  /* q_Ow, wheel CoM */
} Kinematics;

static int geometry_of(OracleConfig config, Geometry *geo)
{
	static const double origin[3] = {0, 0, 0};
	memset(geo, 0, sizeof *geo);
	switch (config) {
	case ORACLE_RWA_CLAMPED:          geo->hub = HUB_NONE; break;
	case ORACLE_RWA_ISOLATOR_CLAMPED: geo->hub = HUB_NONE; geo->isolated = true; break;
	case ORACLE_SC_RWA:               geo->hub = HUB_SPACECRAFT; break;
	case ORACLE_SC_RWA_ISOLATOR:      geo->hub = HUB_SPACECRAFT; geo->isolated = true; break;
	case ORACLE_RIGID_HUB_RWA:        geo->hub = HUB_TEST; break;
	default: return -1;
	}
	memcpy(geo->r_O, geo->hub == HUB_SPACECRAFT ? spacecraft_reference : origin, sizeof geo->r_O);
	/* The port (Op, or Ok with the isolator) sits at O with R = I (docs/MODEL.md §8, §12). */
	double op_height = geo->isolated ? -height_base : 0.0;
	memcpy(geo->r_Op, geo->r_O, sizeof geo->r_Op);
	geo->r_Op[2] += op_height;
	memcpy(geo->r_Ok, geo->r_Op, sizeof geo->r_Op);
	memcpy(geo->r_S, geo->r_Op, sizeof geo->r_Op);
	memcpy(geo->r_B, geo->r_Op, sizeof geo->r_Op);
	memcpy(geo->r_Ow, geo->r_Op, sizeof geo->r_Op);
	geo->r_Ok[2] += height_base;
	geo->r_S[2] += height_isolator;
	geo->r_B[2] += height_bearing;
	geo->r_Ow[2] += height_wheel;
	return 0;
}

static void layout(const Geometry *geo, OracleModel *model)
{
	int n = 0;
	model->hub = model->modes = model->isolator = -1;
	model->n_modes = 0;
	if (geo->hub != HUB_NONE) {
		model->hub = n;
		n += 6;
	}
	if (geo->hub == HUB_SPACECRAFT) {
		model->modes = n;
		model->n_modes = APPENDAGES * MODES_PER_APPENDAGE;
		n += model->n_modes;
	}
	if (geo->isolated) {
		model->isolator = n;
		n += 6;
	}
	model->bearing = n;
	model->n = n + 6;
}

/* Sets map (6 x n) to the selector of the 6 coordinates at offset. */
static void select_block(int n, int offset, double *map)
{
	memset(map, 0, 6 * (size_t)n * sizeof *map);
	for (int i = 0; i < 6; i++)
		map[i + 6 * (offset + i)] = 1.0;
}

/* Inverts the relative-motion definitions (docs/MODEL.md §3, eq. 9):
 *   dq_S = tau_{S,Op} q_Op - tau_{S,Ok} q_Ok  =>  q_Op = tau_{Op,S} (dq_S + tau_{S,Ok} q_Ok)
 *   dq_B = tau_{B,Ow} q_Ow - tau_{B,Op} q_Op  =>  q_Ow = tau_{Ow,B} (dq_B + tau_{B,Op} q_Op)
 * and the base (clamp or hub) moves as q_O at the port. */
static void kinematics(const OracleModel *model, const Geometry *geo, Kinematics *kin)
{
	int n = model->n;
	double base[6 * ORACLE_MAX_DOF], at_point[6 * ORACLE_MAX_DOF], sel[6 * ORACLE_MAX_DOF];
	if (model->hub >= 0)
		select_block(n, model->hub, kin->hub);
	else
		memset(kin->hub, 0, sizeof kin->hub);
	if (geo->isolated) {
		transport_map(n, geo->r_S, geo->r_O, kin->hub, at_point);
		select_block(n, model->isolator, sel);
		for (int i = 0; i < 6 * n; i++)
			at_point[i] += sel[i];
		transport_map(n, geo->r_Op, geo->r_S, at_point, kin->plate);
	} else {
		transport_map(n, geo->r_Op, geo->r_O, kin->hub, kin->plate);
	}
	transport_map(n, geo->r_B, geo->r_Op, kin->plate, base);
	select_block(n, model->bearing, sel);
	for (int i = 0; i < 6 * n; i++)
		base[i] += sel[i];
	transport_map(n, geo->r_Ow, geo->r_B, base, kin->wheel);
}

/* ---- Mass, gyroscopic, stiffness and damping matrices --------------------------------- */

/* M += map' D_G map for a rigid body whose CoM motion is map. */
static void add_rigid_body(OracleModel *model, const double *map, const RigidBody *body)
{
	double D[36];
	rigid_mass_at_com(body, D);
	add_congruence(model->n, model->M, map, D);
}

/* Appendage i cantilevered at its root (docs/MODEL.md §8): with q_root = tau_{root,O} q_O,
 * the Craig-Bampton kinetic energy of [q_root; eta] is [D_root L'; L I], so in [q_O; eta]
 * the hub block gets tau' D_root tau (= the rigid body moved to O), the coupling is
 * L' = L tau_{root,O}, and eta has unit modal mass. */
static void add_appendage(OracleModel *model, const Geometry *geo, int index)
{
	const Appendage *app = &appendages[index];
	int n = model->n, first_mode = model->modes + MODES_PER_APPENDAGE * index;
	double root[6 * ORACLE_MAX_DOF];
	double hub[6 * ORACLE_MAX_DOF], body[6 * ORACLE_MAX_DOF];
	select_block(n, model->hub, hub);
	transport_map(n, app->body.com, geo->r_O, hub, body);
	add_rigid_body(model, body, &app->body);
	transport_map(n, app->root, geo->r_O, hub, root);
	for (int j = 0; j < MODES_PER_APPENDAGE; j++) {
		int e = first_mode + j;
		for (int c = 0; c < n; c++) {
			double coupling = 0.0;
			for (int k = 0; k < 6; k++)
				coupling += app->participation[j][k] * root[k + 6 * c];
			model->M[e + n * c] += coupling;
			model->M[c + n * e] += coupling;
		}
		model->M[e + n * e] += 1.0;
		double w = 2.0 * pi * app->freq_hz[j];
		model->K[e + n * e] = w * w;
		model->C[e + n * e] = 2.0 * modal_damping * w;
	}
}

static void add_hub(OracleModel *model, const Geometry *geo)
{
	double hub[6 * ORACLE_MAX_DOF], body[6 * ORACLE_MAX_DOF];
	const RigidBody *rigid = geo->hub == HUB_SPACECRAFT ? &spacecraft_hub : &test_hub;
	if (geo->hub == HUB_NONE)
		return;
	select_block(model->n, model->hub, hub);
	transport_map(model->n, rigid->com, geo->r_O, hub, body);
	add_rigid_body(model, body, rigid);
	if (geo->hub == HUB_SPACECRAFT)
		for (int i = 0; i < APPENDAGES; i++)
			add_appendage(model, geo, i);
}

/* Wheel spinning at Omega about z (docs/MODEL.md §4, eqs. 11-13): T = J theta'' + w x h with
 * h = Jz Omega z, i.e. Tx = Jr theta_x'' + h theta_y', Ty = Jr theta_y'' - h theta_x'. */
static void add_wheel(OracleModel *model, const Kinematics *kin, double wheel_speed)
{
	const RigidBody wheel = {wheel_mass, {wheel_jr, wheel_jr, wheel_jz}, {0, 0, 0}};
	double gyroscopic[36] = {0};
	double h = wheel_jz * wheel_speed;
	add_rigid_body(model, kin->wheel, &wheel);
	gyroscopic[3 + 6 * 4] = h;
	gyroscopic[4 + 6 * 3] = -h;
	add_congruence(model->n, model->G, kin->wheel, gyroscopic);
}

/* ---- Inputs and outputs --------------------------------------------------------------- */

/* Virtual work: a wrench W applied where the motion is map gives the generalised force
 * map' W. Tm: +Tm z on the wheel, -Tm z on the plate (docs/MODEL.md §5); d at the wheel CoM. */
static void add_inputs(OracleModel *model, const Kinematics *kin)
{
	int n = model->n;
	for (int c = 0; c < n; c++) {
		model->B[c + n * 0] = kin->wheel[5 + 6 * c] - kin->plate[5 + 6 * c];
		for (int k = 0; k < 5; k++)
			model->B[c + n * (1 + k)] = kin->wheel[k + 6 * c];
	}
}

/* Y (6 x n) = tau_{G,P}' K_G (selector of the spring's coordinates): the wrench a
 * spring-damper at G applies to its parent body, reduced at P (docs/MODEL.md §3, eq. 10). */
static void spring_wrench_on_parent(int n, int offset, const double r_g[3], const double r_p[3],
                                    const double diag[6], double *Y)
{
	double tau[36];
	transport(r_g, r_p, tau);
	memset(Y, 0, 6 * (size_t)n * sizeof *Y);
	for (int i = 0; i < 6; i++)
		for (int k = 0; k < 6; k++)
			Y[i + 6 * (offset + k)] = tau[k + 6 * i] * diag[k];
}

static void diagonal_of(const DiagonalRates *rates, double diag[6])
{
	diag[0] = diag[1] = diag[2] = rates->translation;
	diag[3] = diag[4] = rates->rotation;
	diag[5] = rates->spin;
}

/* Diagonal spring-damper acting on its own relative coordinates (docs/MODEL.md §3, eq. 9). */
static void add_spring_damper(OracleModel *model, int offset, const SpringDamper *sd)
{
	double k[6], c[6];
	int n = model->n;
	diagonal_of(&sd->stiffness, k);
	diagonal_of(&sd->damping, c);
	for (int i = 0; i < 6; i++) {
		int d = offset + i;
		model->K[d + n * d] = k[i];
		model->C[d + n * d] = c[i];
	}
}

/* acc = q_O''. F: the clamp holds the plate (clamped, so its inertia drops out); it takes the
 * bearing wrench on the plate plus the motor reaction -Tm z, or with the isolator the
 * isolator's wrench on its base at Ok. */
static void add_outputs(OracleModel *model, const Geometry *geo, const Kinematics *kin)
{
	double k[6], c[6];
	int n = model->n;
	if (geo->hub != HUB_NONE) {
		memcpy(model->Ya, kin->hub, 6 * (size_t)n * sizeof *model->Ya);
		return;
	}
	const SpringDamper *sd = geo->isolated ? &isolator : &bearing;
	int offset = geo->isolated ? model->isolator : model->bearing;
	const double *r_g = geo->isolated ? geo->r_S : geo->r_B;
	const double *r_p = geo->isolated ? geo->r_Ok : geo->r_Op;
	diagonal_of(&sd->stiffness, k);
	diagonal_of(&sd->damping, c);
	spring_wrench_on_parent(n, offset, r_g, r_p, k, model->Yp);
	spring_wrench_on_parent(n, offset, r_g, r_p, c, model->Yv);
	if (!geo->isolated)
		model->Yu[5 + ORACLE_NY * 0] = -1.0;
}

int oracle_model(OracleConfig config, double wheel_speed, OracleModel *model)
{
	Geometry geo;
	Kinematics kin;
	if (!model || !isfinite(wheel_speed) || geometry_of(config, &geo) != 0)
		return -1;
	memset(model, 0, sizeof *model);
	layout(&geo, model);
	kinematics(model, &geo, &kin);
	add_hub(model, &geo);
	/* Without the isolator the plate is part of the hub (or clamped, then its map is 0). */
	add_rigid_body(model, kin.plate, &plate);
	add_wheel(model, &kin, wheel_speed);
	add_spring_damper(model, model->bearing, &bearing);
	if (geo.isolated)
		add_spring_damper(model, model->isolator, &isolator);
	add_inputs(model, &kin);
	add_outputs(model, &geo, &kin);
	return 0;
}

/* ---- First-order form and eigenvalues ------------------------------------------------- */

/* Coordinates with stiffness keep their position as a state; the others (free-floating
 * rigid-body positions, the bearing's spin angle) are cyclic: only their velocity is. */
static int elastic_coordinates(const OracleModel *model, int *elastic)
{
	int n = model->n, count = 0;
	for (int j = 0; j < n; j++) {
		bool stiff = false;
		for (int i = 0; i < n; i++)
			stiff = stiff || model->K[i + n * j] != 0.0;
		if (stiff)
			elastic[count++] = j;
	}
	return count;
}

/* A position output of a cyclic coordinate would be unobservable from the states. */
static bool outputs_use_cyclic_positions(const OracleModel *model, const int *elastic, int ne)
{
	for (int j = 0, e = 0; j < model->n; j++) {
		if (e < ne && elastic[e] == j) {
			e++;
			continue;
		}
		for (int i = 0; i < ORACLE_NY; i++)
			if (model->Yp[i + ORACLE_NY * j] != 0.0)
				return true;
	}
	return false;
}

/* X = M^-1 [K(:, elastic), C + G, B]: n x (ne + n + NU), by Cholesky. */
static int solve_mass(const OracleModel *model, const int *elastic, int ne, double *X)
{
	int n = model->n;
	double M[ORACLE_MAX_DOF * ORACLE_MAX_DOF];
	memcpy(M, model->M, (size_t)n * n * sizeof *M);
	for (int e = 0; e < ne; e++)
		memcpy(&X[n * e], &model->K[n * elastic[e]], (size_t)n * sizeof *X);
	for (int i = 0; i < n * n; i++)
		X[n * ne + i] = model->C[i] + model->G[i];
	memcpy(&X[n * (ne + n)], model->B, (size_t)n * ORACLE_NU * sizeof *X);
	int info = LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', n, ne + n + ORACLE_NU, M, n, X, n);
	return info == 0 ? 0 : 1;
}

/* x = [q_elastic; q']:  q_elastic' = S q',  q'' = -M^-1 (K_e q_elastic + (C+G) q' - B u),
 * y = Ya q'' + Yv q' + Yp q + Yu u. */
int oracle_state_space(OracleConfig config, double wheel_speed, OracleStateSpace *ss)
{
	OracleModel model;
	int elastic[ORACLE_MAX_DOF];
	double X[ORACLE_MAX_DOF * (2 * ORACLE_MAX_DOF + ORACLE_NU)];
	double YaX[ORACLE_NY * (2 * ORACLE_MAX_DOF + ORACLE_NU)];
	if (!ss || oracle_model(config, wheel_speed, &model) != 0)
		return -1;
	int n = model.n, ne = elastic_coordinates(&model, elastic), nx = ne + n;
	if (outputs_use_cyclic_positions(&model, elastic, ne))
		return 2;
	if (solve_mass(&model, elastic, ne, X) != 0)
		return 1;
	matmul(ORACLE_NY, n, ne + n + ORACLE_NU, model.Ya, false, X, YaX);
	memset(ss, 0, sizeof *ss);
	ss->nx = nx;
	for (int e = 0; e < ne; e++)
		ss->A[e + nx * (ne + elastic[e])] = 1.0;
	for (int c = 0; c < ne + n; c++)
		for (int i = 0; i < n; i++)
			ss->A[(ne + i) + nx * c] = -X[i + n * c];
	for (int u = 0; u < ORACLE_NU; u++)
		for (int i = 0; i < n; i++)
			ss->B[(ne + i) + nx * u] = X[i + n * (ne + n + u)];
	for (int i = 0; i < ORACLE_NY; i++) {
		for (int e = 0; e < ne; e++)
			ss->C[i + ORACLE_NY * e] = model.Yp[i + ORACLE_NY * elastic[e]] - YaX[i + ORACLE_NY * e];
		for (int j = 0; j < n; j++)
			ss->C[i + ORACLE_NY * (ne + j)] =
				model.Yv[i + ORACLE_NY * j] - YaX[i + ORACLE_NY * (ne + j)];
		for (int u = 0; u < ORACLE_NU; u++)
			ss->D[i + ORACLE_NY * u] =
				model.Yu[i + ORACLE_NY * u] + YaX[i + ORACLE_NY * (ne + n + u)];
	}
	return 0;
}

int oracle_eigenvalues(OracleConfig config, double wheel_speed, double *re, double *im,
                       int capacity, int *n)
{
	static const int no_vectors = 1;
	OracleStateSpace ss;
	double dummy[1];
	if (!re || !im || !n)
		return -1;
	int status = oracle_state_space(config, wheel_speed, &ss);
	if (status != 0)
		return status;
	if (capacity < ss.nx)
		return -1;
	int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', ss.nx, ss.A, ss.nx, re, im, dummy,
	                         no_vectors, dummy, no_vectors);
	if (info != 0)
		return 1;
	*n = ss.nx;
	return 0;
}

/* ---- Frequency response --------------------------------------------------------------- */

/* re + j im (CMPLX is C11 but glibc hides it from clang). */
static double complex make_complex(double re, double im) { return re + im * I; }

/* Q = (K - w^2 M + j w (C + G))^-1 B, then y = (Yp + j w Yv - w^2 Ya) Q + Yu. */
int oracle_freqresp(OracleConfig config, double wheel_speed, double w, double *G_re,
                    double *G_im)
{
	OracleModel model;
	double complex Z[ORACLE_MAX_DOF * ORACLE_MAX_DOF], Q[ORACLE_MAX_DOF * ORACLE_NU];
	lapack_int pivots[ORACLE_MAX_DOF];
	if (!G_re || !G_im || !(w > 0.0) || !isfinite(w) ||
	    oracle_model(config, wheel_speed, &model) != 0)
		return -1;
	int n = model.n;
	for (int i = 0; i < n * n; i++)
		Z[i] = make_complex(model.K[i] - w * w * model.M[i], w * (model.C[i] + model.G[i]));
	for (int i = 0; i < n * ORACLE_NU; i++)
		Q[i] = model.B[i];
	if (LAPACKE_zgesv(LAPACK_COL_MAJOR, n, ORACLE_NU, Z, n, pivots, Q, n) != 0)
		return 1;
	for (int u = 0; u < ORACLE_NU; u++)
		for (int i = 0; i < ORACLE_NY; i++) {
			double complex y = model.Yu[i + ORACLE_NY * u];
			for (int j = 0; j < n; j++) {
				int ij = i + ORACLE_NY * j;
				y += make_complex(model.Yp[ij] - w * w * model.Ya[ij], w * model.Yv[ij]) * Q[j + n * u];
			}
			G_re[i + ORACLE_NY * u] = creal(y);
			G_im[i + ORACLE_NY * u] = cimag(y);
		}
	return 0;
}
