/* glue.h — one generated model behind function pointers, so that driver.c is compiled once
 * and linked with each model's glue.c (compiled with that model's header). */
#ifndef CODEGEN_GLUE_H
#define CODEGEN_GLUE_H

#include <stddef.h>

typedef struct {
	int nx, nu, ny;
	const char *param;           /* the runtime parameter's name, or NULL */
	size_t params_size;          /* sizeof NAME_params */
	void (*default_params)(void *p);
	void (*set_param)(void *p, double si);
	void (*matrices)(const void *p, double *A, double *B, double *C, double *D);
	void (*derivatives)(const void *p, const double *x, const double *u, double *dx, double *y);
	void (*step_rk4)(const void *p, double *x, const double *u, double dt);
	int (*discretize)(const void *p, double dt, double *Ad, double *Bd, double *work);
	const char *const *state_names, *const *input_names, *const *output_names;
	int discretize_work;         /* NAME_DISCRETIZE_WORK */
	/* emit-c --dt (else dt is 0 and the functions NULL): the discrete model */
	double dt;
	int tustin;                  /* --discrete tustin */
	double range[2];             /* the runtime parameter's declared range, SI */
	size_t state_size;           /* sizeof NAME_state */
	void (*init)(void *s, const double *x0);
	int (*step)(const void *p, void *s, const double *u, double *y);
	int (*discrete_matrices)(const void *p, double *Ad, double *Bd, double *Cd, double *Dd);
	double *(*state_x)(void *s);
} GeneratedModel;

extern const GeneratedModel generated_model;

#endif
