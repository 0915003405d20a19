/* oracle.h — an independent, hand-written second-order model of the paper's configurations,
 * the reference the compiler's assembled state-space models are tested against.
 *
 *   M q'' + (C + G) q' + K q = B u          y = Ya q'' + Yv q' + Yp q + Yu u
 *
 * It is built from first principles (Lagrange: rigid-body and Craig-Bampton kinetic energy,
 * spring potential, Rayleigh dissipation, and the wheel's gyroscopic torque w x h): no TITOP
 * block, no channel inversion, nothing shared with compiler/ or runtime/.
 *
 * Generalised coordinates q, in this order, each present only where the configuration has it:
 *   q_O  (6)  motion of the hub's reference point O (free-floating configurations only);
 *   eta  (9)  appendage modal coordinates (spacecraft configurations, docs/MODEL.md §8, §12);
 *   dq_S (6)  isolator relative motion at its elastic centre S (docs/MODEL.md §6);
 *   dq_B (6)  bearing relative motion at B, wheel minus plate (docs/MODEL.md §3, §5).
 * Absolute body motions follow from these by rigid transport, so the free-floating
 * rigid-body positions never enter the stiffness: they, and the bearing's free spin angle,
 * are cyclic, and the first-order form keeps only the velocities of cyclic coordinates.
 * Its eigenvalues hold no Jordan block at 0, and the tiny gyroscopic pair stays accurate.
 *
 * Inputs  u = [Tm, dFx, dFy, dFz, dTx, dTy] (N, N*m): motor torque (+Tm about z on the wheel,
 *           -Tm on the plate) and the wheel disturbance wrench at the wheel CoM (docs/MODEL.md §5).
 * Outputs y = F   (clamped configurations): the wrench the RWA applies to the clamp, reduced at
 *               the clamp point (Op without isolator, Ok with), [Fx Fy Fz Tx Ty Tz];
 *           acc (free-floating configurations): inertial acceleration of the hub's reference
 *               point O (O_SC, or the test hub's CoM), [ax ay az alpha_x alpha_y alpha_z].
 * Units SI, wheel speed in rad/s, axes = spacecraft axes, spin axis +z.
 *
 * Status: 0 ok, < 0 bad argument, > 0 LAPACK failure. No allocation outlives a call:
 * every result goes into a caller-owned struct or array. */
#ifndef PORTNET_ORACLE_H
#define PORTNET_ORACLE_H

typedef enum {
	ORACLE_RWA_CLAMPED = 1,          /* RWA without isolator, plate clamped at Op */
	ORACLE_RWA_ISOLATOR_CLAMPED = 2, /* RWA with isolator, clamped at Ok */
	ORACLE_SC_RWA = 3,               /* flexible spacecraft, plate fixed to the hub at Op = O_SC */
	ORACLE_SC_RWA_ISOLATOR = 4,      /* flexible spacecraft, isolated RWA with Ok = O_SC */
	ORACLE_RIGID_HUB_RWA = 5         /* rigid test hub (100 kg), plate fixed at the hub CoM */
} OracleConfig;

enum {
	ORACLE_NU = 6,                   /* [Tm, dFx, dFy, dFz, dTx, dTy] */
	ORACLE_NY = 6,                   /* F or acc */
	ORACLE_MAX_DOF = 27,             /* 6 + 9 + 6 + 6 */
	ORACLE_MAX_STATES = 2 * ORACLE_MAX_DOF
};

/* The rigid test hub of configuration 5, at its CoM (which is also its port). */
#define ORACLE_TEST_HUB_MASS 100.0
#define ORACLE_TEST_HUB_JX 10.0
#define ORACLE_TEST_HUB_JY 12.0
#define ORACLE_TEST_HUB_JZ 8.0

/* The second-order model. Matrices are column-major with leading dimension n (or ORACLE_NY). */
typedef struct {
	int n;                                     /* number of generalised coordinates */
	int n_modes;                               /* appendage modes among them */
	int hub, modes, isolator, bearing;         /* offsets of the blocks in q, -1 if absent */
	double M[ORACLE_MAX_DOF * ORACLE_MAX_DOF]; /* mass, symmetric positive definite */
	double C[ORACLE_MAX_DOF * ORACLE_MAX_DOF]; /* damping, symmetric */
	double G[ORACLE_MAX_DOF * ORACLE_MAX_DOF]; /* gyroscopic, skew-symmetric, linear in Omega */
	double K[ORACLE_MAX_DOF * ORACLE_MAX_DOF]; /* stiffness, symmetric */
	double B[ORACLE_MAX_DOF * ORACLE_NU];      /* generalised force of each input */
	double Ya[ORACLE_NY * ORACLE_MAX_DOF];     /* output maps, see the equation above */
	double Yv[ORACLE_NY * ORACLE_MAX_DOF];
	double Yp[ORACLE_NY * ORACLE_MAX_DOF];
	double Yu[ORACLE_NY * ORACLE_NU];
} OracleModel;

/* First-order form  x' = A x + B u, y = C x + D u, with x = [positions of the coordinates
 * that have stiffness; all velocities]. Column-major, leading dimension nx (or ORACLE_NY). */
typedef struct {
	int nx;
	double A[ORACLE_MAX_STATES * ORACLE_MAX_STATES];
	double B[ORACLE_MAX_STATES * ORACLE_NU];
	double C[ORACLE_NY * ORACLE_MAX_STATES];
	double D[ORACLE_NY * ORACLE_NU];
} OracleStateSpace;

int oracle_model(OracleConfig config, double wheel_speed, OracleModel *model);
int oracle_state_space(OracleConfig config, double wheel_speed, OracleStateSpace *ss);

/* All eigenvalues of the first-order form (dgeev). capacity >= ORACLE_MAX_STATES is always
 * enough; *n receives the number written (the state count, pairs listed twice). */
int oracle_eigenvalues(OracleConfig config, double wheel_speed, double *re, double *im,
                       int capacity, int *n);

/* G(jw) from the second-order equations (complex LU, zgesv), w > 0 in rad/s:
 * ORACLE_NY x ORACLE_NU, column-major. */
int oracle_freqresp(OracleConfig config, double wheel_speed, double w, double *G_re,
                    double *G_im);

#endif
