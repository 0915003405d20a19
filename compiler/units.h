/* units.h — physical dimensions and unit expressions.
 *
 * A dimension is a vector of exponents of metre, kilogram, second and radian, stored in
 * halves so that sqrt(kg) (participation factors) is exact. The radian is tracked as a
 * dimension of its own, so that N/m and N*m/rad, or Hz and s^-1, are told apart.
 * Every value is held in SI internally (angles in rad, frequencies in rad/s: 1 Hz = 2 pi rad/s). */
#ifndef PORTNET_UNITS_H
#define PORTNET_UNITS_H

#define PN_PI 3.14159265358979323846

enum { DIM_M, DIM_KG, DIM_S, DIM_RAD, DIM_N };

typedef struct {
	signed char half[DIM_N];   /* exponent * 2 */
} Dim;

/* Every exponent of every dimension stays within +-DIM_MAX_EXPONENT, so that a product of
 * dimensions can never wrap around the signed char and come out as another dimension. */
enum { DIM_MAX_EXPONENT = 60, DIM_MAX_HALF = 2 * DIM_MAX_EXPONENT };

extern const Dim dim_none;

int dim_equal(Dim a, Dim b);
int dim_is_none(Dim a);
/* a*b and a/b into *out; return 0 (out untouched) if an exponent would leave
 * +-DIM_MAX_EXPONENT. */
int dim_mul(Dim a, Dim b, Dim *out);
int dim_div(Dim a, Dim b, Dim *out);
/* a^(num/den) with den 1 or 2; returns 0 if an exponent would not be a multiple of 1/2
 * or would leave +-DIM_MAX_EXPONENT. */
int dim_pow(Dim a, int num, int den, Dim *out);
/* Readable form in base units, e.g. "kg*m^2*s^-2", "1" for dimensionless. buf >= 64. */
const char *dim_format(Dim a, char *buf, int size);

/* The SI unit of a as text that units_parse and the lexer read back ("rad/s", "kg*m^2/s^2"),
 * "" for dimensionless; NULL when an exponent is a half (sqrt(kg)) or beyond +-20, or buf is
 * too small. */
const char *units_si_text(Dim a, char *buf, int size);

/* Parses a unit expression as lexed ("N*m/rad", "g*m^2", "rpm", "s^-1") into its SI scale
 * and dimension. Returns 0, or with the offending atom copied to bad (size >= 32) -1 for an
 * unknown unit, -2 for an atom's exponent beyond +-20 and -3 for a product whose
 * exponent leaves +-DIM_MAX_EXPONENT. */
int units_parse(const char *text, double *scale, Dim *dim, char *bad, int bad_size);

/* A dimension given by a unit text, for field tables ("N/m"); dies on a bad table entry. */
Dim units_dim(const char *text);

#endif
