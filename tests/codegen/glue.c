/* glue.c — generated_model (glue.h) for the model NAME, compiled with
 *   -DCG_NAME=NAME -DCG_UPPER=UPPER-CASE-NAME [-DCG_PARAM=P] -include NAME.h
 *   [-DCG_DT -DCG_TUSTIN=0|1 -DCG_RANGE_LO=SI -DCG_RANGE_HI=SI]
 * where P is the runtime parameter the driver varies; CG_DT: the model was emitted with
 * --dt, P's declared range LO:HI. */
#include "glue.h"

#define CAT_(a, b) a##_##b
#define CAT(a, b) CAT_(a, b)
#define FN(s) CAT(CG_NAME, s)
#define TEXT_(a) #a
#define TEXT(a) TEXT_(a)
typedef FN(params) Params;

static void default_params(void *p) { FN(default_params)(p); }

static void set_param(void *p, double si)
{
#ifdef CG_PARAM
	((Params *)p)->CG_PARAM = si;
#else
	(void)p;
	(void)si;
#endif
}

static void matrices(const void *p, double *A, double *B, double *C, double *D)
{
	FN(matrices)(p, A, B, C, D);
}

static void derivatives(const void *p, const double *x, const double *u, double *dx, double *y)
{
	FN(derivatives)(p, x, u, dx, y);
}

static void step_rk4(const void *p, double *x, const double *u, double dt) { FN(step_rk4)(p, x, u, dt); }

static int discretize(const void *p, double dt, double *Ad, double *Bd, double *work)
{
	return FN(discretize)(p, dt, Ad, Bd, work);
}

#ifdef CG_DT
static void init(void *s, const double *x0) { FN(init)(s, x0); }
static int step(const void *p, void *s, const double *u, double *y) { return FN(step)(p, s, u, y); }
static int discrete_matrices(const void *p, double *Ad, double *Bd, double *Cd, double *Dd)
{
	return FN(discrete_matrices)(p, Ad, Bd, Cd, Dd);
}
static double *state_x(void *s) { return ((FN(state) *)s)->x; }
#endif

const GeneratedModel generated_model = {
	CAT(CG_UPPER, NX), CAT(CG_UPPER, NU), CAT(CG_UPPER, NY),
#ifdef CG_PARAM
	TEXT(CG_PARAM),
#else
	NULL,
#endif
	sizeof(Params), default_params, set_param, matrices, derivatives, step_rk4, discretize,
	FN(state_names), FN(input_names), FN(output_names), CAT(CG_UPPER, DISCRETIZE_WORK),
#ifdef CG_DT
	CAT(CG_UPPER, DT), CG_TUSTIN, {CG_RANGE_LO, CG_RANGE_HI}, sizeof(FN(state)), init, step, discrete_matrices, state_x,
#else
	0, 0, {0, 0}, 0, NULL, NULL, NULL, NULL,
#endif
};
