/* cli_campbell.c — `portnet campbell`: the modes of the model for each value of a --vary
 * sweep, each followed along the sweep by eigenvector correlation (pn_campbell_step), and
 * labelled forward or backward whirl where that can be told.
 *
 * CSV columns (a contract): NAME,mode_id,freq_hz,damping,whirl
 *   NAME      the varied param, in its declared unit
 *   mode_id   1, 2, ...: one line of the diagram, the same physical mode at every value;
 *             numbered in order of first appearance in the band (then of frequency)
 *   whirl     forward | backward | none (not a whirling mode, or the sense cannot be told:
 *             every mode at zero spin)
 * Rows: parameter value by parameter value, mode_id ascending; only modes inside --band.
 *
 * Whirl coordinates: for every flywheel, its two gyroscopic states x1, x2 (docs/MODEL.md §4:
 * e1·g and e2·g with g = −Jz Ω n × θ̇, a fixed rotation of the wheel's tilt rate in the
 * plane normal to its axis n), with the sign of its speed as the sense.
 *
 * Each step's modes and vectors (its "eigen" record) are computed apart from the tracking: by
 * dgeev (pn_modes_vectors) for every mode, or, with --band on a model of
 * PN_MODES_ARNOLDI_MIN states or more, by shift-invert Arnoldi for the modes of the band
 * widened by BAND_MARGIN on each side (pn_modes_band_vectors), at most BAND_CAP of them; the
 * tracking (pn_campbell_track) then follows them in step order. A mode that leaves the widened
 * band and comes back starts a new line on that path (dgeev's tracks every mode).
 * Under MPI (mpi_split.h) each rank computes the records of its block of steps and writes
 * them, binary, to a scratch file that mpi_split_join appends to rank 0's in rank order;
 * rank 0 then tracks them all in step order: the tracking is that of one process on the same
 * numbers, so the output is the same bytes. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "escape.h"
#include "mpi_split.h"
#include "outfile.h"
#include "resolve.h"
#include "units.h"

typedef struct {
	int n;                    /* points at this step */
	pn_campbell_point *points;
} Step;

/* The band path's band: the job's widened by this factor below and above, so that lines are
 * followed a little outside it; at most BAND_CAP modes there. */
#define BAND_MARGIN 1.25
enum { BAND_CAP = 256 };

/* One step's modes and vectors, as the tracking takes them (buffers reused step to step). */
typedef struct {
	int nx, m, n_axes, cap;
	pn_mode *modes;
	double *right, *left, *part;
	pn_whirl_axes *axes;
} Eigen;

static void eigen_reserve(Eigen *e, int nx, int cap, int n_axes)
{
	if (nx != e->nx || cap > e->cap) {
		free(e->modes);
		free(e->right);
		free(e->left);
		free(e->part);
		e->modes = malloc(sizeof *e->modes * (size_t)(cap + 1));
		e->right = malloc(sizeof(double) * 2 * (size_t)nx * (size_t)cap + 1);
		e->left = malloc(sizeof(double) * 2 * (size_t)nx * (size_t)cap + 1);
		e->part = malloc(sizeof(double) * (size_t)nx * (size_t)cap + 1);
		if (!e->modes || !e->right || !e->left || !e->part)
			die("out of memory");
		e->nx = nx;
		e->cap = cap;
	}
	free(e->axes);
	e->axes = malloc(sizeof *e->axes * (size_t)(n_axes + 1));
	if (!e->axes)
		die("out of memory");
	e->n_axes = n_axes;
}

static void eigen_free(Eigen *e)
{
	free(e->modes);
	free(e->right);
	free(e->left);
	free(e->part);
	free(e->axes);
	memset(e, 0, sizeof *e);
}

static int band_path(const CampbellJob *job, int nx)
{
	return job->has_band && nx >= PN_MODES_ARNOLDI_MIN;
}

/* The modes a step of nx states may have on its path. */
static int step_cap(const CampbellJob *job, int nx)
{
	return band_path(job, nx) && nx > BAND_CAP ? BAND_CAP : nx;
}

/* One pn_whirl_axes per flywheel whose x1, x2 states are in the model. */
static int whirl_axes(Arena *arena, const Netlist *net, const Model *m, pn_whirl_axes **out)
{
	pn_whirl_axes *axes = arena_alloc(arena, sizeof *axes * (size_t)(net->n_elements + 1));
	int n = 0;
	for (int e = 0; e < net->n_elements; e++) {
		const Element *el = &net->elements[e];
		if (el->kind != EL_FLYWHEEL)
			continue;
		const char *x1 = arena_printf(arena, "%s.x1", el->path), *x2 = arena_printf(arena, "%s.x2", el->path);
		int ix = -1, iy = -1;
		for (int i = 0; i < m->sys.nx; i++) {
			ix = !strcmp(m->state_names[i], x1) ? i : ix;
			iy = !strcmp(m->state_names[i], x2) ? i : iy;
		}
		if (ix >= 0 && iy >= 0)
			axes[n++] = (pn_whirl_axes){ix, iy, (el->speed > 0) - (el->speed < 0)};
	}
	*out = axes;
	return n;
}

/* Step k compiled into scratch (released by the caller after the step) and its eigen record
 * computed into *e. */
static int step_eigen(const CampbellJob *job, Arena *scratch, Diag *diag, int k, Eigen *e)
{
	Netlist net;
	Model model;
	if (analysis_compile_step(scratch, diag, job->file, job->opt, job->vary, k, &net, &model))
		return EXIT_MODEL;
	int nx = model.sys.nx, band = band_path(job, nx), status;
	pn_whirl_axes *axes;
	int n_axes = whirl_axes(scratch, &net, &model, &axes);
	eigen_reserve(e, nx, step_cap(job, nx), n_axes);
	memcpy(e->axes, axes, sizeof *axes * (size_t)n_axes);
	if (band)
		status = pn_modes_band_vectors(&model.sys, -1, job->band_lo / BAND_MARGIN, job->band_hi * BAND_MARGIN,
		                               PN_MODES_AUTO, e->cap, e->modes, e->right, e->left, e->part, &e->m);
	else
		status = pn_modes_vectors(&model.sys, e->modes, e->right, e->left, e->part, &e->m);
	if (band && status == PN_EARG)
		diag_error(diag, job->locs.block, "the band holds %d modes at %s, more than the %d a Campbell diagram of a model "
		           "this big follows: narrow --band", e->m, vary_step_text(scratch, job->vary, k), BAND_CAP);
	else if (status)
		diag_error(diag, job->locs.block, "eigenvalues of the model at %s: %s", vary_step_text(scratch, job->vary, k),
		           pn_strerror(status));
	model_free(&model);
	return status ? EXIT_MODEL : 0;
}

/* Step k's record followed on its tracks (the workspace made at the first step); the points go
 * to arena, which the diagram needs after the last step. */
static int step_track(const CampbellJob *job, Arena *arena, Arena *scratch, Diag *diag, int k, const Eigen *e,
                      pn_campbell **cb, Step *step)
{
	if (!*cb && pn_campbell_create_cap(cb, e->nx, step_cap(job, e->nx)))
		die("out of memory");
	step->points = arena_alloc(arena, sizeof *step->points * (size_t)(e->m + 1));
	step->n = e->m;
	if (e->nx == pn_campbell_states(*cb)
	    && pn_campbell_track(*cb, e->m, e->modes, e->right, e->left, e->part, e->n_axes, e->axes, step->points)
	           == PN_OK)
		return 0;
	diag_error(diag, job->locs.block, "the number of states changes along the sweep (at %s): "
	           "a Campbell diagram needs the same model structure at every value",
	           vary_step_text(scratch, job->vary, k));
	return EXIT_MODEL;
}

/* ---- the records between ranks ------------------------------------------------------------ */

static void put_record(FILE *fp, const Eigen *e)
{
	int head[3] = {e->nx, e->m, e->n_axes};
	size_t vn = 2 * (size_t)e->nx * (size_t)e->m;
	fwrite(head, sizeof head, 1, fp);
	fwrite(e->modes, sizeof *e->modes, (size_t)e->m, fp);
	fwrite(e->right, sizeof(double), vn, fp);
	fwrite(e->left, sizeof(double), vn, fp);
	fwrite(e->part, sizeof(double), (size_t)e->nx * (size_t)e->m, fp);
	fwrite(e->axes, sizeof *e->axes, (size_t)e->n_axes, fp);
}

static int get_record(FILE *fp, Eigen *e)
{
	int head[3];
	if (fread(head, sizeof head, 1, fp) != 1 || head[0] < 0 || head[1] < 0 || head[1] > head[0] || head[2] < 0)
		return -1;
	eigen_reserve(e, head[0], head[1] > e->cap || head[0] != e->nx ? head[1] : e->cap, head[2]);
	e->m = head[1];
	size_t vn = 2 * (size_t)e->nx * (size_t)e->m;
	if (fread(e->modes, sizeof *e->modes, (size_t)e->m, fp) != (size_t)e->m || fread(e->right, sizeof(double), vn, fp) != vn
	    || fread(e->left, sizeof(double), vn, fp) != vn
	    || fread(e->part, sizeof(double), (size_t)e->nx * (size_t)e->m, fp) != (size_t)e->nx * (size_t)e->m
	    || fread(e->axes, sizeof *e->axes, (size_t)e->n_axes, fp) != (size_t)e->n_axes)
		return -1;
	return 0;
}

static int in_band(const CampbellJob *job, const pn_campbell_point *p)
{
	return !job->has_band || (p->mode.freq_hz >= job->band_lo && p->mode.freq_hz <= job->band_hi);
}

/* mode_id of every track (0: never in the band), numbered by first appearance. */
static int number_tracks(const CampbellJob *job, Arena *arena, const Step *steps, int n_steps,
                         int **ids_out)
{
	int n_tracks = 0;
	for (int k = 0; k < n_steps; k++)
		for (int i = 0; i < steps[k].n; i++)
			n_tracks = steps[k].points[i].track + 1 > n_tracks ? steps[k].points[i].track + 1 : n_tracks;
	int *ids = arena_alloc(arena, sizeof *ids * (size_t)(n_tracks + 1)), next = 1;
	for (int k = 0; k < n_steps; k++)
		for (int i = 0; i < steps[k].n; i++) {   /* points are sorted by frequency */
			const pn_campbell_point *p = &steps[k].points[i];
			if (in_band(job, p) && !ids[p->track])
				ids[p->track] = next++;
		}
	*ids_out = ids;
	return next - 1;
}

static const char *whirl_text(int sense)
{
	return sense == PN_WHIRL_FORWARD ? "forward" : sense == PN_WHIRL_BACKWARD ? "backward" : "none";
}

static int write_csv(const CampbellJob *job, const Step *steps, int n_steps, const int *ids, int n_ids)
{
	OutFile out;
	if (outfile_open(&out, job->output))
		return EXIT_MODEL;
	escape_csv(out.fp, job->vary->name);
	fprintf(out.fp, ",mode_id,freq_hz,damping,whirl\n");
	for (int k = 0; k < n_steps; k++)
		for (int id = 1; id <= n_ids; id++)
			for (int i = 0; i < steps[k].n; i++) {
				const pn_campbell_point *p = &steps[k].points[i];
				if (ids[p->track] != id || !in_band(job, p))
					continue;
				fprintf(out.fp, "%.12e,%d,%.12e,%.12e,%s\n", job->vary->declared[k], id,
				        p->mode.freq_hz, p->mode.damping, whirl_text(p->sense));
			}
	return outfile_commit(&out) ? EXIT_MODEL : 0;
}

/* ---- the figure ------------------------------------------------------------------------ */

/* The sense most points of a line agree on (none when they do not say). */
static int line_sense(const Step *steps, int n_steps, int track)
{
	int fwd = 0, bwd = 0;
	for (int k = 0; k < n_steps; k++)
		for (int i = 0; i < steps[k].n; i++)
			if (steps[k].points[i].track == track) {
				fwd += steps[k].points[i].sense == PN_WHIRL_FORWARD;
				bwd += steps[k].points[i].sense == PN_WHIRL_BACKWARD;
			}
	return fwd > bwd ? PN_WHIRL_FORWARD : bwd > fwd ? PN_WHIRL_BACKWARD : PN_WHIRL_UNKNOWN;
}

static void add_line(const CampbellJob *job, Arena *arena, const Step *steps, int n_steps, int track,
                     int id, Figure *fig)
{
	double *y = arena_alloc(arena, sizeof(double) * (size_t)n_steps);
	for (int k = 0; k < n_steps; k++) {
		y[k] = NAN;   /* a gap where the line is outside the band (or absent) */
		for (int i = 0; i < steps[k].n; i++)
			if (steps[k].points[i].track == track && in_band(job, &steps[k].points[i]))
				y[k] = steps[k].points[i].mode.freq_hz;
	}
	int sense = line_sense(steps, n_steps, track);
	const char *label = sense == PN_WHIRL_UNKNOWN ? arena_printf(arena, "mode %d", id)
	                                              : arena_printf(arena, "mode %d %s", id, whirl_text(sense));
	if (job->name)
		label = arena_printf(arena, "%s: %s", job->name, label);
	PlotCurve c = {label, n_steps, job->vary->declared, y, 1, fig->n_colors + id - 1, 1,
	               sense == PN_WHIRL_BACKWARD};
	plot_add_curve(arena, &fig->panels[0], &c);
}

/* f = 1 x the param, when the param is a frequency (the synchronous excitation line). */
static void add_synchronous_line(const CampbellJob *job, Arena *arena, const Netlist *net, Figure *fig)
{
	Dim hz = units_dim("Hz");
	for (int i = 0; i < net->n_params; i++) {
		const Param *p = &net->params[i];
		if (strcmp(p->name, job->vary->name) || !value_is_scalar(&p->value) || !dim_equal(p->value.dim[0], hz))
			continue;
		double scale, hz_scale;
		Dim d;
		char bad[32];
		if (units_parse("Hz", &hz_scale, &d, bad, sizeof bad))
			return;
		scale = p->unit_scale / hz_scale;   /* declared unit -> Hz */
		double *y = arena_alloc(arena, sizeof(double) * (size_t)job->vary->n);
		for (int k = 0; k < job->vary->n; k++) {
			y[k] = job->vary->declared[k] * scale;
			if (job->has_band && (y[k] < job->band_lo || y[k] > job->band_hi))
				y[k] = NAN;
		}
		PlotCurve c = {arena_printf(arena, "1 x %s", p->name), job->vary->n, job->vary->declared, y, 1, 6, 0, 1};
		plot_add_curve(arena, &fig->panels[0], &c);
	}
}

static void campbell_figure(const CampbellJob *job, Arena *arena, const Netlist *net, const Step *steps,
                            int n_steps, const int *ids, int n_ids, Figure *fig)
{
	if (!fig->kind) {
		fig->kind = "campbell";
		fig->n_panels = 1;
		const char *slash = strrchr(job->file, '/');
		fig->title = arena_printf(arena, "Campbell diagram (%s)", slash ? slash + 1 : job->file);
		fig->panels[0].xlabel = arena_printf(arena, "%s (%s)", job->vary->name, job->vary->unit ? job->vary->unit : "SI");
		fig->panels[0].ylabel = "natural frequency (Hz)";
		add_synchronous_line(job, arena, net, fig);
	}
	int n_tracks = 0;
	for (int k = 0; k < n_steps; k++)
		for (int i = 0; i < steps[k].n; i++)
			n_tracks = steps[k].points[i].track + 1 > n_tracks ? steps[k].points[i].track + 1 : n_tracks;
	for (int id = 1; id <= n_ids; id++)
		for (int t = 0; t < n_tracks; t++)
			if (ids[t] == id)
				add_line(job, arena, steps, n_steps, t, id, fig);
	fig->n_colors += n_ids;
}

/* Every step's points: computed and tracked step by step in one process; under MPI each rank
 * computes its block's records, and rank 0 tracks them all after the join. Returns the exit
 * status (every rank's largest under MPI). */
static int campbell_steps(const CampbellJob *job, Arena *arena, Diag *diag, Step *steps)
{
	int n_steps = job->vary->n, lo = 0, hi = n_steps, split = job->split && mpi_split_size() > 1, status = 0;
	Eigen e = {0};
	pn_campbell *cb = NULL;
	Arena scratch;
	arena_init(&scratch);
	if (split)
		mpi_split_range(n_steps, &lo, &hi);
	FILE *records = split ? (mpi_split_rank() > 0 ? mpi_split_sink() : outfile_scratch()) : NULL;
	if (split && !records)
		status = EXIT_MODEL;
	for (int k = lo; !status && k < hi; k++) {
		status = step_eigen(job, &scratch, diag, k, &e);
		if (!status && split)
			put_record(records, &e);
		else if (!status)
			status = step_track(job, arena, &scratch, diag, k, &e, &cb, &steps[k]);
		arena_free(&scratch);
	}
	if (split) {
		if (!status && records && (fflush(records) || ferror(records)))
			status = EXIT_MODEL;
		status = mpi_split_join(records, status);
		if (!status && mpi_split_rank() == 0) {
			rewind(records);
			for (int k = 0; !status && k < n_steps; k++) {
				if (get_record(records, &e))
					die("campbell: the records of the ranks are short or damaged");
				status = step_track(job, arena, &scratch, diag, k, &e, &cb, &steps[k]);
				arena_free(&scratch);
			}
		}
		if (records)
			fclose(records);
	}
	pn_campbell_destroy(cb);
	eigen_free(&e);
	arena_free(&scratch);
	return status;
}

int cli_campbell_job_run(const CampbellJob *job, Arena *arena, Diag *diag, Figure *fig)
{
	if (fig && fig->kind && strcmp(fig->kind, "campbell")) {
		diag_error(diag, job->locs.block, "this analysis draws a Campbell diagram into a figure that already holds a %s plot", fig->kind);
		return EXIT_MODEL;
	}
	int n_steps = job->vary->n, status = 0;
	Step *steps = arena_alloc(arena, sizeof *steps * (size_t)n_steps);
	status = campbell_steps(job, arena, diag, steps);
	if (status || (job->split && mpi_split_rank() > 0))
		return status;
	int *ids, n_ids = number_tracks(job, arena, steps, n_steps, &ids);
	status = write_csv(job, steps, n_steps, ids, n_ids);
	if (!status && fig) {
		Netlist net;
		ParamOverride *ov;
		int n_ov = vary_overrides(arena, job->opt, NULL, 0, &ov);
		if (resolve_file(arena, diag, job->file, ov, n_ov, &net))
			return EXIT_MODEL;
		campbell_figure(job, arena, &net, steps, n_steps, ids, n_ids, fig);
	}
	return status;
}

/* ---- the command ---------------------------------------------------------------------- */

int cli_campbell(const Options *opt, Arena *arena, Diag *diag)
{
	if (!opt->vary) {
		fprintf(stderr, "portnet: error: campbell needs --vary NAME=START:STEP:STOP\n"
		                "(portnet --help lists the commands and options)\n");
		return EXIT_USAGE;
	}
	CampbellJob job = {0};
	job.file = opt->file;
	job.opt = opt;
	job.output = opt->output;
	job.split = 1;
	if (opt->band) {
		if (analysis_parse_band(opt->band, &job.band_lo, &job.band_hi))
			return EXIT_USAGE;
		job.has_band = 1;
	}
	Vary vary;
	int vary_exit = vary_from_options(arena, diag, opt, &vary);
	if (vary_exit)
		return vary_exit;
	job.vary = &vary;
	if (analysis_check_size(opt, &vary, 0))
		return EXIT_USAGE;
	Figure fig = {0};
	int status = cli_campbell_job_run(&job, arena, diag, opt->plot ? &fig : NULL);
	if (!status && opt->plot && plot_write_svg(&fig, opt->plot))
		status = EXIT_MODEL;
	return status;
}
