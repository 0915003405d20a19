/* cli_modes.c — `portnet modes`: eigenvalues of the assembled model as modes (frequency,
 * damping, dominant states), optionally for each value of a --vary sweep, optionally only
 * those in a --band (pn_modes_band: dgeevx below PN_MODES_ARNOLDI_MIN states, the same rows
 * as without --band minus those outside it; shift-invert Arnoldi on the sparse A above). */
#include <math.h>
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
                        const pn_mode *modes, int count, const Vary *vary, int k)
{
	int csv = opt->format && !strcmp(opt->format, "csv");
	for (int i = 0; i < count; i++) {
		const char *dom = dominant_text(arena, m, &modes[i]);
		if (csv) {
			if (vary)
				fprintf(fp, "%.12e,", vary->declared[k]);
			fprintf(fp, "%d,%.12e,%.12e,", i + 1, modes[i].freq_hz, modes[i].damping);
			escape_csv(fp, dom);
			fprintf(fp, ",%.3e\n", modes[i].cond);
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
		fprintf(fp, "mode,freq_hz,damping,dominant,cond\n");
		return;
	}
	if (vary)
		fprintf(fp, "%12s  ", arena_printf(arena, "%s[%s]", vary->name, vary->unit ? vary->unit : "SI"));
	fprintf(fp, "%5s  %14s  %12s  %s\n", "mode", "freq_hz", "damping", "dominant states");
}

/* Modes of one compiled model (names and modes in arena); returns 0 or EXIT_MODEL with a
 * message. */
static int modes_of(Arena *arena, Diag *diag, const Options *opt, const Vary *vary, int k,
                    Model *model, pn_mode **modes, int *count)
{
	Netlist net;
	if (analysis_compile_step(arena, diag, opt->file, opt, vary, k, &net, model))
		return EXIT_MODEL;
	*modes = arena_alloc(arena, sizeof **modes * (size_t)(model->sys.nx + 1));
	double lo, hi;
	int status = opt->band && !analysis_parse_band(opt->band, &lo, &hi)
	                 ? pn_modes_band(&model->sys, model->n_structural_zeros, lo, hi, PN_MODES_AUTO, *modes, count)
	                 : pn_modes_structural(&model->sys, model->n_structural_zeros, *modes, NULL, NULL, NULL, count);
	if (status) {
		diag_error(diag, NULL, "eigenvalues of the model: %s", pn_strerror(status));
		model_free(model);
		return EXIT_MODEL;
	}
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
	int count;
	if (modes_of(scratch, diag, opt, vary, k, &model, &modes, &count))
		return EXIT_MODEL;
	int status = 0;
	if (k == first)   /* nothing is written before the first model compiles */
		status = open_output(opt, arena, vary, out);
	if (!status)
		print_modes(out->fp, scratch, opt, &model, modes, count, vary, k);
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
