/* geom.h — small dense geometry for 3-vectors, 3x3 and 6x6 matrices (row-major here;
 * element models convert to the runtime's column-major when they build a pn_ss). */
#ifndef PORTNET_GEOM_H
#define PORTNET_GEOM_H

typedef struct {          /* local -> global: p_global = origin + R p_local */
	double origin[3];
	double R[9];
} Transform;

void transform_identity(Transform *t);
/* outer then inner: the frame `inner` given in the coordinates of `outer`. */
void transform_compose(const Transform *outer, const Transform *inner, Transform *out);
void transform_point(const Transform *t, const double local[3], double global[3]);
void transform_point_inverse(const Transform *t, const double global[3], double local[3]);

void mat3_mul(const double a[9], const double b[9], double out[9]);
void mat3_transpose(const double a[9], double out[9]);
void mat3_vec(const double a[9], const double v[3], double out[3]);
/* R A R^T */
void mat3_rotate(const double R[9], const double A[9], double out[9]);
/* Largest |R^T R - I| entry, and the determinant: for orthonormality checks. */
double mat3_orthonormal_error(const double R[9]);
double mat3_det(const double a[9]);
/* [v]x, the cross-product matrix of MODEL §0. */
void mat3_cross(const double v[3], double out[9]);

/* tau_XY of MODEL §0 (6x6, row-major): motion transport, with XY = y - x. */
void tau6(const double x[3], const double y[3], double out[36]);
void mat6_mul(const double a[36], const double b[36], double out[36]);
void mat6_transpose(const double a[36], double out[36]);
/* blkdiag(R, R) A blkdiag(R, R)^T */
void mat6_rotate(const double R[9], const double A[36], double out[36]);

double vec3_dist(const double a[3], const double b[3]);

#endif
