/* cli_modes.c — `portnet modes`: eigenvalues of the assembled model as modes (frequency,
 * damping, dominant states; in CSV also the shape, the mode's participation by coordinate),
 * optionally for each value of a --vary sweep, optionally only
 * those in a --band (pn_modes_band: dgeevx below PN_MODES_ARNOLDI_MIN states, the same rows
 * as without --band minus those outside it; shift-invert Arnoldi on the sparse A above). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "escape.h"
#include "cli.h"
#include "mpi_split.h"
#include "resolve.h"

static const char *dominant_text(Arena *arena, const Model *m, const pn_mode *md)
{
	const char *text = "";
	for (int i = 0; i < 3 && md->dominant[i] >= 0; i++)
		text = arena_printf(arena, "%s%s%s", text, i ? " " : "", m->state_names[md->dominant[i]]);
	return text;
}

/* ---- shapes -------------------------------------------------------------------------------- */
/* A mode's shape, as portnet compare and portnet test pair modes by it (csvdiff.c): the share
 * of each coordinate of each element (or block) in the mode, |sum_i conj(l_i) r_i| over its
 * states i (a spring DOF's dq and dqdot, an appendage mode's eta and etadot, a wheel's x1, a
 * block's x1), normalised to sum 1 (l, r the left and right eigenvectors, l^H r = 1). The
 * coordinates are the elements' own (a spring's DOFs are in its axes): a rotation of the whole
 * model leaves the shares as they are, and so does the number of rigid-body lines. Shares of
 * at least 0.0005, the largest first: "rw.bearing.rx:0.455 rw.bearing.ry:0.455 rw.wheel.x1:0.045".
 * Above SHAPE_MAX_STATES (the eigenvectors take 32 nx^2 bytes) and under --band from
 * PN_MODES_ARNOLDI_MIN states (Arnoldi finds no left vectors) the cell is empty. */
enum { SHAPE_MAX_STATES = 1000 };

/* The coordinate a state belongs to: its element or block (the longest path that prefixes its
 * name), then the state's own name without dq./dqdot. and .eta/.etadot. */
static const char *coordinate(Arena *arena, const Netlist *net, const char *state)
{
	size_t best = 0;
	for (int p = 0; p < net->n_elements + net->n_blocks; p++) {
		const char *path = p < net->n_elements ? net->elements[p].path : net->blocks[p - net->n_elements].path;
		size_t len = strlen(path);
		if (len > best && !strncmp(state, path, len) && state[len] == '.')
			best = len;
	}
	if (!best)
		return state;
	const char *own = state + best + 1;
	if (!strncmp(own, "dq.", 3) || !strncmp(own, "dqdot.", 6))
		own = strchr(own, '.') + 1;
	size_t n = strlen(own);
	if (n > 7 && !strcmp(own + n - 7, ".etadot"))
		n -= 7;
	else if (n > 4 && !strcmp(own + n - 4, ".eta"))
		n -= 4;
	return arena_printf(arena, "%.*s.%.*s", (int)best, state, (int)n, own);
}

/* part[i]: the coordinate of state i, an index into *names (n_parts of them). */
static int *state_parts(Arena *arena, const Netlist *net, const Model *m, const char ***names, int *n_parts)
{
	int nx = m->sys.nx, *part = arena_alloc(arena, sizeof(int) * (size_t)(nx + 1));
	*names = arena_alloc(arena, sizeof(char *) * (size_t)(nx + 1));
	*n_parts = 0;
	for (int i = 0; i < nx; i++) {
		const char *c = coordinate(arena, net, m->state_names[i]);
		int p = 0;
		while (p < *n_parts && strcmp((*names)[p], c))
			p++;
		if (p == *n_parts)
			(*names)[(*n_parts)++] = c;
		part[i] = p;
	}
	return part;
}

typedef struct {
	int part;
	double share;
} Share;

/* Largest first, as printed (to 3 decimals: shares equal by symmetry stay in path order). */
static int share_order(const void *x, const void *y)
{
	const Share *a = x, *b = y;
	double u = round(a->share * 1000), v = round(b->share * 1000);
	return u > v ? -1 : u < v ? 1 : a->part - b->part;
}

static const char *shape_text(Arena *arena, const char *const *names, Share *shares, int n)
{
	double total = 0;
	for (int p = 0; p < n; p++)
		total += shares[p].share;
	for (int p = 0; p < n; p++)
		shares[p].share = total > 0 ? shares[p].share / total : 0;
	qsort(shares, (size_t)n, sizeof *shares, share_order);
	const char *text = "";
	for (int p = 0; p < n; p++)
		if (shares[p].share >= 0.0005)
			text = arena_printf(arena, "%s%s%s:%.3f", text, *text ? " " : "", names[shares[p].part], shares[p].share);
	return text;
}

/* shapes[k] for each of the count modes, from their vectors (interleaved complex, nx each). */
static const char **mode_shapes(Arena *arena, const Netlist *net, const Model *m, const double *right,
                                const double *left, int count)
{
	const char **names;
	int nx = m->sys.nx, n, *part = state_parts(arena, net, m, &names, &n);
	const char **shapes = arena_alloc(arena, sizeof(char *) * (size_t)(count + 1));
	double *re = arena_alloc(arena, sizeof(double) * (size_t)(n + 1)), *im = arena_alloc(arena, sizeof(double) * (size_t)(n + 1));
	Share *shares = arena_alloc(arena, sizeof *shares * (size_t)(n + 1));
	for (int k = 0; k < count; k++) {
		const double *r = right + 2 * (size_t)nx * (size_t)k, *l = left + 2 * (size_t)nx * (size_t)k;
		memset(re, 0, sizeof(double) * (size_t)n);
		memset(im, 0, sizeof(double) * (size_t)n);
		for (int i = 0; i < nx; i++)
			{   /* conj(l_i) r_i */
				re[part[i]] += l[2 * i] * r[2 * i] + l[2 * i + 1] * r[2 * i + 1];
				im[part[i]] += l[2 * i] * r[2 * i + 1] - l[2 * i + 1] * r[2 * i];
			}
		for (int p = 0; p < n; p++)
			shares[p] = (Share){p, hypot(re[p], im[p])};
		shapes[k] = shape_text(arena, names, shares, n);
	}
	return shapes;
}

/* Relative error bound |error| / |lambda| above which a mode is flagged: its frequency and
 * damping may then be wrong in the sixth significant digit the table prints. */
#define ILL_CONDITIONED 1e-6

/* A note for a mode whose eigenvalue is ill-conditioned: its condition number, how far the
 * eigenvalue may be from the printed one (pn_mode.error, rad/s) and what that allows of the
 * damping (error / |lambda|). "" when well-conditioned and for a structural zero (0 by the
 * netlist's structure and within its bound of 0 as computed). */
static const char *condition_note(Arena *arena, const pn_mode *md)
{
	double mod = hypot(md->re, md->im);
	if (md->zero || md->error <= ILL_CONDITIONED * mod)
		return "";
	if (md->error >= mod)
		return arena_printf(arena, "  [ill-conditioned: cond %.1e, |error| <= %.1e rad/s, as large as the eigenvalue]",
		                    md->cond, md->error);
	return arena_printf(arena, "  [ill-conditioned: cond %.1e, |error| <= %.1e rad/s, damping +- %.1e]",
	                    md->cond, md->error, md->error / mod);
}

static void print_modes(FILE *fp, Arena *arena, const Options *opt, const Model *m,
                        const pn_mode *modes, const char *const *shapes, int count, const Vary *vary, int k)
{
	int csv = opt->format && !strcmp(opt->format, "csv");
	for (int i = 0; i < count; i++) {
		const char *dom = dominant_text(arena, m, &modes[i]);
		if (csv) {
			if (vary)
				fprintf(fp, "%.12e,", vary->declared[k]);
			fprintf(fp, "%d,%.12e,%.12e,", i + 1, modes[i].freq_hz, modes[i].damping);
			escape_csv(fp, dom);
			fprintf(fp, ",%.3e,", modes[i].cond);
			escape_csv(fp, shapes ? shapes[i] : "");
			fputc('\n', fp);
		} else {
			if (vary)
				fprintf(fp, "%12.6g  ", vary->declared[k]);
			/* %f of a frequency of 1e299 Hz (a damping of 1e300) is 300 digits wide */
			fprintf(fp, modes[i].freq_hz < 1e7 ? "%5d  %14.6f  %12.6e  %s%s\n" : "%5d  %14.6e  %12.6e  %s%s\n",
			        i + 1, modes[i].freq_hz, modes[i].damping, dom, condition_note(arena, &modes[i]));
		}
	}
}

static void print_header(FILE *fp, Arena *arena, const Options *opt, const Vary *vary)
{
	if (opt->format && !strcmp(opt->format, "csv")) {
		if (vary) {
			escape_csv(fp, vary->name);
			fputc(',', fp);
		}
		fprintf(fp, "mode,freq_hz,damping,dominant,cond,shape\n");
		return;
	}
	if (vary)
		fprintf(fp, "%12s  ", arena_printf(arena, "%s[%s]", vary->name, vary->unit ? vary->unit : "SI"));
	fprintf(fp, "%5s  %14s  %12s  %s\n", "mode", "freq_hz", "damping", "dominant states");
}

/* The modes (and their vectors) with a frequency in [lo, hi] Hz, moved to the front; how many. */
static int keep_band(pn_mode *modes, double *right, double *left, int nx, int count, double lo, double hi)
{
	int kept = 0;
	size_t len = 2 * (size_t)nx;
	for (int k = 0; k < count; k++)
		if (modes[k].freq_hz >= lo && modes[k].freq_hz <= hi) {
			modes[kept] = modes[k];
			memmove(right + len * (size_t)kept, right + len * (size_t)k, sizeof(double) * len);
			memmove(left + len * (size_t)kept, left + len * (size_t)k, sizeof(double) * len);
			kept++;
		}
	return kept;
}

/* Modes of one compiled model (names, modes and their shapes in arena; shapes NULL when
 * they are not computed); returns 0 or EXIT_MODEL with a message. */
static int modes_of(Arena *arena, Diag *diag, const Options *opt, const Vary *vary, int k,
                    Model *model, pn_mode **modes, const char ***shapes, int *count)
{
	Netlist net;
	if (analysis_compile_step(arena, diag, opt->file, opt, vary, k, &net, model))
		return EXIT_MODEL;
	int nx = model->sys.nx;
	*modes = arena_alloc(arena, sizeof **modes * (size_t)(nx + 1));
	*shapes = NULL;
	double lo = 0, hi = 0;
	int band = opt->band && !analysis_parse_band(opt->band, &lo, &hi);
	/* a band of a dense model is its modes in the band (pn_modes_band below the Arnoldi size):
	 * taken from all of them here, with their vectors */
	int with_shapes = nx <= SHAPE_MAX_STATES && (!band || nx < PN_MODES_ARNOLDI_MIN);
	double *right = with_shapes ? arena_alloc(arena, sizeof(double) * 2 * (size_t)nx * (size_t)nx + 1) : NULL;
	double *left = with_shapes ? arena_alloc(arena, sizeof(double) * 2 * (size_t)nx * (size_t)nx + 1) : NULL;
	int status = band && !with_shapes
	                 ? pn_modes_band(&model->sys, model->n_structural_zeros, lo, hi, PN_MODES_AUTO, *modes, count)
	                 : pn_modes_structural(&model->sys, model->n_structural_zeros, *modes, right, left, NULL, count);
	if (status) {
		diag_error(diag, NULL, "eigenvalues of the model: %s", pn_strerror(status));
		model_free(model);
		return EXIT_MODEL;
	}
	if (band && with_shapes)
		*count = keep_band(*modes, right, left, nx, *count, lo, hi);
	if (with_shapes)
		*shapes = mode_shapes(arena, &net, model, right, left, *count);
	return 0;
}

/* Opens the output (an MPI rank other than 0: a scratch file that mpi_split_join sends to
 * rank 0) and, on rank 0, writes the header. */
static int open_output(const Options *opt, Arena *arena, const Vary *vary, OutFile *out)
{
	if (mpi_split_rank() > 0) {
		memset(out, 0, sizeof *out);
		out->held = 1;   /* outfile_abort closes it */
		return (out->fp = mpi_split_sink()) ? 0 : EXIT_MODEL;
	}
	if (outfile_open(out, opt->output))
		return EXIT_MODEL;
	print_header(out->fp, arena, opt, vary);
	return 0;
}

/* Step k, compiled into scratch and printed; the first step (of this MPI rank's) opens the
 * output. */
static int modes_step(const Options *opt, Arena *arena, Arena *scratch, Diag *diag, const Vary *vary,
                      int k, int first, OutFile *out)
{
	Model model;
	pn_mode *modes;
	const char **shapes;
	int count;
	if (modes_of(scratch, diag, opt, vary, k, &model, &modes, &shapes, &count))
		return EXIT_MODEL;
	int status = 0;
	if (k == first)   /* nothing is written before the first model compiles */
		status = open_output(opt, arena, vary, out);
	if (!status)
		print_modes(out->fp, scratch, opt, &model, modes, shapes, count, vary, k);
	model_free(&model);
	return status;
}

int cli_modes(const Options *opt, Arena *arena, Diag *diag)
{
	if (opt->format && strcmp(opt->format, "csv") && strcmp(opt->format, "table")) {
		diag_line(stderr, "portnet: --format must be table or csv, got '%s'", opt->format);
		return EXIT_USAGE;
	}
	double lo, hi;
	if (opt->band && analysis_parse_band(opt->band, &lo, &hi))
		return EXIT_USAGE;
	Vary vary, *vp = NULL;
	if (opt->vary) {
		int status = vary_from_options(arena, diag, opt, &vary);
		if (status)
			return status;
		vp = &vary;
		if (analysis_check_size(opt, vp, 0))
			return EXIT_USAGE;
	}
	OutFile out = {0};
	Arena scratch;   /* one step's compile, released after the step */
	arena_init(&scratch);
	int status = 0, first, last;
	mpi_split_range(vp ? vp->n : 1, &first, &last);   /* all the steps in one process */
	for (int k = first; !status && k < last; k++) {
		status = modes_step(opt, arena, &scratch, diag, vp, k, first, &out);
		arena_free(&scratch);
	}
	status = mpi_split_join(out.fp, status);
	if (status || mpi_split_rank() > 0) {
		outfile_abort(&out);
		return status;
	}
	return outfile_commit(&out) ? EXIT_MODEL : 0;
}
