/* geom.c — see geom.h. */
#include "geom.h"

#include <math.h>
#include <string.h>

void transform_identity(Transform *t)
{
	memset(t, 0, sizeof *t);
	t->R[0] = t->R[4] = t->R[8] = 1;
}

void mat3_mul(const double a[9], const double b[9], double out[9])
{
	double r[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
	memcpy(out, r, sizeof r);
}

void mat3_transpose(const double a[9], double out[9])
{
	double r[9];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			r[j * 3 + i] = a[i * 3 + j];
	memcpy(out, r, sizeof r);
}

void mat3_vec(const double a[9], const double v[3], double out[3])
{
	double r[3];
	for (int i = 0; i < 3; i++)
		r[i] = a[i * 3] * v[0] + a[i * 3 + 1] * v[1] + a[i * 3 + 2] * v[2];
	memcpy(out, r, sizeof r);
}

void mat3_rotate(const double R[9], const double A[9], double out[9])
{
	double Rt[9], t[9];
	mat3_transpose(R, Rt);
	mat3_mul(A, Rt, t);
	mat3_mul(R, t, out);
}

double mat3_det(const double a[9])
{
	return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
	       a[2] * (a[3] * a[7] - a[4] * a[6]);
}

double mat3_orthonormal_error(const double R[9])
{
	double Rt[9], p[9], worst = 0;
	mat3_transpose(R, Rt);
	mat3_mul(Rt, R, p);
	for (int i = 0; i < 9; i++)
		worst = fmax(worst, fabs(p[i] - (i % 4 == 0 ? 1 : 0)));
	return worst;
}

void mat3_cross(const double v[3], double out[9])
{
	double r[9] = {0, -v[2], v[1], v[2], 0, -v[0], -v[1], v[0], 0};
	memcpy(out, r, sizeof r);
}

void transform_point(const Transform *t, const double local[3], double global[3])
{
	double r[3];
	mat3_vec(t->R, local, r);
	for (int i = 0; i < 3; i++)
		global[i] = t->origin[i] + r[i];
}

void transform_point_inverse(const Transform *t, const double global[3], double local[3])
{
	double d[3] = {global[0] - t->origin[0], global[1] - t->origin[1], global[2] - t->origin[2]};
	double Rt[9];
	mat3_transpose(t->R, Rt);
	mat3_vec(Rt, d, local);
}

void transform_compose(const Transform *outer, const Transform *inner, Transform *out)
{
	Transform r;
	transform_point(outer, inner->origin, r.origin);
	mat3_mul(outer->R, inner->R, r.R);
	*out = r;
}

void tau6(const double x[3], const double y[3], double out[36])
{
	double xy[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]}, c[9];
	mat3_cross(xy, c);
	memset(out, 0, 36 * sizeof *out);
	for (int i = 0; i < 6; i++)
		out[i * 6 + i] = 1;
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			out[i * 6 + 3 + j] = c[i * 3 + j];
}

void mat6_mul(const double a[36], const double b[36], double out[36])
{
	double r[36];
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++) {
			double s = 0;
			for (int k = 0; k < 6; k++)
				s += a[i * 6 + k] * b[k * 6 + j];
			r[i * 6 + j] = s;
		}
	memcpy(out, r, sizeof r);
}

void mat6_transpose(const double a[36], double out[36])
{
	double r[36];
	for (int i = 0; i < 6; i++)
		for (int j = 0; j < 6; j++)
			r[j * 6 + i] = a[i * 6 + j];
	memcpy(out, r, sizeof r);
}

void mat6_rotate(const double R[9], const double A[36], double out[36])
{
	double R6[36] = {0}, R6t[36], t[36];
	for (int b = 0; b < 2; b++)
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				R6[(3 * b + i) * 6 + 3 * b + j] = R[i * 3 + j];
	mat6_transpose(R6, R6t);
	mat6_mul(A, R6t, t);
	mat6_mul(R6, t, out);
}

double vec3_dist(const double a[3], const double b[3])
{
	return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
	            (a[2] - b[2]) * (a[2] - b[2]));
}
