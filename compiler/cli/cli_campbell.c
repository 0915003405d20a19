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
 * plane normal to its axis n), with the sign of its speed as the sense. */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "analysis.h"
#include "escape.h"
#include "resolve.h"
#include "units.h"

typedef struct {
	int n;                    /* points at this step */
	pn_campbell_point *points;
} Step;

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

/* Step k: compiled into scratch (released by the caller after the step); its tracked
 * points, which the diagram needs after the last step, go to arena. */
static int step_model(const CampbellJob *job, Arena *arena, Arena *scratch, Diag *diag, int k,
                      pn_campbell **cb, Step *step)
{
	Netlist net;
	Model model;
	if (analysis_compile_step(scratch, diag, job->file, job->opt, job->vary, k, &net, &model))
		return EXIT_MODEL;
	if (!*cb && pn_campbell_create(cb, model.sys.nx))
		die("out of memory");
	pn_whirl_axes *axes;
	int n_axes = whirl_axes(scratch, &net, &model, &axes);
	step->points = arena_alloc(arena, sizeof *step->points * (size_t)(model.sys.nx + 1));
	int status = pn_campbell_step(*cb, &model.sys, n_axes, axes, step->points, &step->n);
	if (status == PN_EARG) {
		diag_error(diag, job->locs.block, "the number of states changes along the sweep (at %s): "
		           "a Campbell diagram needs the same model structure at every value",
		           vary_step_text(scratch, job->vary, k));
	} else if (status) {
		diag_error(diag, job->locs.block, "eigenvalues of the model at %s: %s",
		           vary_step_text(scratch, job->vary, k), pn_strerror(status));
	}
	model_free(&model);
	return status ? EXIT_MODEL : 0;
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

int cli_campbell_job_run(const CampbellJob *job, Arena *arena, Diag *diag, Figure *fig)
{
	if (fig && fig->kind && strcmp(fig->kind, "campbell")) {
		diag_error(diag, job->locs.block, "this analysis draws a Campbell diagram into a figure that already holds a %s plot", fig->kind);
		return EXIT_MODEL;
	}
	int n_steps = job->vary->n, status = 0;
	Step *steps = arena_alloc(arena, sizeof *steps * (size_t)n_steps);
	pn_campbell *cb = NULL;
	Arena scratch;
	arena_init(&scratch);
	for (int k = 0; !status && k < n_steps; k++) {
		status = step_model(job, arena, &scratch, diag, k, &cb, &steps[k]);
		arena_free(&scratch);
	}
	pn_campbell_destroy(cb);
	if (status)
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
