/* worst.h — the worst-case gain of one block of an LFR over its box, one frequency at a time
 * (worst.c), and what `portnet worst` builds on it: the band refinement and summary
 * (worst_band.c), the robust stability margin (worst_stability.c), Monte Carlo samples
 * (worst_samples.c). docs/ROBUST.md says what each number guarantees.
 *
 * A Worst is one worker: its buffers are its own (one per thread), the Lfr is shared and read
 * only. Deltas are per block (n_blocks values in [-1, 1]); lfr_value() turns them into SI. */
#ifndef PORTNET_WORST_H
#define PORTNET_WORST_H

#include <complex.h>
#include <stdint.h>

#include "cli.h"
#include "lfr.h"

typedef struct {
	const Lfr *l;
	int k;                       /* blocks (uncertain params) */
	int row0, rows, col0, cols;  /* the block of Fu asked for */
	double *nominal_delta;       /* k: the nominal model's point of the box */
	double complex *m;           /* M(jw) at the current frequency */
	double *dc;                  /* delta per channel */
	double complex *g;
	double *work;
	unsigned long long seed;     /* the fixed sequence of the lower bound's search */
	long evals, freqs;           /* Fu evaluations and M(jw) evaluations, for the report */
	/* the certified upper bound (runtime mu kernel, pn_worst_gain_upper) */
	int n_mu;                    /* blocks with a repetition */
	pn_mu_block *mu;
	double complex *msel;        /* M restricted to the delta channels and the block asked for */
	pn_mu_cert cert, spare;      /* the gain search's warm start, and the mu route's */
	int warm;                    /* cert holds a previous frequency's scalings */
	int tight;                   /* the last bound was within WORST_RETRY of its lower bound */
	int mu_route;                /* 1: the mu route where the gain search leaves a gap (--refine) */
	int mu_warm;                 /* spare holds the mu route's last scalings */
	long mu_calls, mu_used;      /* mu route calls, and the bounds it improved */
	long uncertified;            /* frequencies where no certificate was found (upper = inf) */
	double *mu_work;
} Worst;

typedef struct {
	double hz, nominal, lower, upper;   /* upper: certified; INFINITY when robust stability is not */
	double *delta;               /* k values: where lower is attained */
} WorstRow;

/* The block of Fu that opt asks for (--from, --to, --channel) into row0, rows, col0, cols: 0,
 * or EXIT_MODEL / EXIT_USAGE after a message. */
int worst_select(Diag *diag, const Options *opt, const Lfr *l, int *row0, int *rows, int *col0, int *cols);

/* The worker for the block (rows outputs from row0, cols inputs from col0) of l. 0, or -1 out
 * of memory. worst_free releases what worst_init took. */
int worst_init(Worst *w, const Lfr *l, int row0, int rows, int col0, int cols);
void worst_free(Worst *w);

/* The gain at one delta (per block) at the current M(jw): sigma-max of the block, or |G_IJ|
 * for one channel. -1 where I - M11 Delta is singular. */
double worst_gain(Worst *w, const double *delta);

/* M(jw) at hz, then the attained lower bound (search from the nominal point, warm: a delta
 * to start from or NULL; without upper and with warm, a local search from warm only) and, with
 * upper set, the certified upper bound. 0, or -1 at a pole of the LFR, a singular point of the
 * box, or a failed mu call. */
int worst_at(Worst *w, double hz, const double *warm, int upper, WorstRow *row);

/* The certified upper bound at the current M(jw) (worst_at's): the gain search warm from the
 * last certificate, then, with w->mu_route and when that is above lower by more than
 * WORST_RETRY, the mu route (worst.c; both certified: the smaller is kept). */
int worst_upper(Worst *w, double lower, double *upper);

#define WORST_RETRY 1e-3

/* ---- worst_band.c ---- */
typedef struct {
	WorstRow *rows;              /* cap rows, each with its delta storage (k values) */
	int n, cap;
} WorstBandExtra;

typedef struct {
	WorstRow worst;              /* the band's highest attained gain (delta: caller's storage) */
	double grid_hz;              /* where the grid alone had its highest */
} WorstBand;

/* The band's worst attained gain over the grid rows (n, in frequency order, with their lower
 * bounds and deltas) and between them: band->worst. With x, the refined points and the
 * log-midpoints where the bounds disagree most are appended to x->rows (up to x->cap), each
 * with its certified upper bound. 0, or -1 as worst_at. */
int worst_band(Worst *w, const WorstRow *rows, int n, WorstBandExtra *x, WorstBand *band);

/* ---- worst_stability.c ---- */
typedef struct {
	double k_lower;              /* certified: stable for every delta in k_lower times the box, at
	                                every frequency of the covered band (INFINITY: no param) */
	double peak_hz, peak_beta;   /* the point of the largest level, and its mu upper bound */
	int covered;                 /* 1: the certificates' intervals cover the band */
	double gap_lo, gap_hi;       /* else the first gap left, Hz */
	int n_points;                /* frequencies certified */
	double k_upper;              /* attained: the norm of delta (INFINITY: none found) */
	double *delta;               /* k values (caller's): the destabilising point, per block */
	double crossing_re, crossing_hz;   /* the LFR closed at delta: its rightmost mode */
	long ray_evals;
} WorstStability;

/* The robust stability margin of l over the band hz[0] .. hz[n_grid - 1] (the grid's points
 * first, then points in the gaps): out, its delta storage the caller's. 0, or -1 at a pole of
 * the LFR or a failed mu call. */
int worst_stability(const Lfr *l, int n_grid, const double *hz, WorstStability *out);

/* ---- worst_samples.c ---- */
/* Coordinate i of sample s in [-1, 1): a function of (seed, s, i) alone (counter-based). */
double worst_sample_delta(uint64_t seed, long sample, int coordinate);
/* n_samples points uniform in the box (delta: k per sample, sample-major) and the gain of the
 * block at each of the n_freq frequencies hz (gain: n_freq per sample), on threads workers;
 * the numbers do not depend on threads. 0; 1 when some point made I - M11 Delta singular
 * (its gain is -1); -1 at a pole of the LFR. */
int worst_samples(const Lfr *l, int row0, int rows, int col0, int cols, int n_freq, const double *hz, long n_samples,
                  uint64_t seed, int threads, double *gain, double *delta);

#endif
