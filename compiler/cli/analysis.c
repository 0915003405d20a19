/* analysis.c — helpers shared by the analysis commands (sweep, campbell, export, run):
 * frequency grids, signal groups and their units, subsystems, one compile per step, the
 * soft limits on an analysis's size. */
#include "analysis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "budget.h"
#include "resolve.h"
#include "units.h"

enum { MAX_DEFAULT_THREADS = 16, MAX_GRID_POINTS = 10000000 };

int analysis_threads(const Options *opt)
{
	if (opt && opt->threads > 0)
		return opt->threads;
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n < 1 ? 1 : n > MAX_DEFAULT_THREADS ? MAX_DEFAULT_THREADS : (int)n;
}

/* ---- frequency grids ------------------------------------------------------------------- */

void analysis_freq_grid_values(const FreqGrid *g, double *hz)
{
	for (int k = 0; k < g->n; k++) {
		double t = g->n > 1 ? (double)k / (g->n - 1) : 0.0;
		hz[k] = g->log ? exp(log(g->start) + t * (log(g->stop) - log(g->start)))
		               : g->start + t * (g->stop - g->start);
	}
	hz[0] = g->start;
	if (g->n > 1)
		hz[g->n - 1] = g->stop;
}

/* A frequency as typed: a number in Hz, or a number followed by a frequency unit. */
static int parse_frequency(const char *text, double *hz)
{
	char *end;
	double v = strtod(text, &end);
	if (end == text)
		return -1;
	while (*end == ' ')
		end++;
	if (*end == '\0') {
		*hz = v;
		return isfinite(v) ? 0 : -1;
	}
	double scale, hz_scale;
	Dim dim, hz_dim;
	char bad[32];
	if (units_parse(end, &scale, &dim, bad, sizeof bad) || units_parse("Hz", &hz_scale, &hz_dim, bad, sizeof bad)
	    || !dim_equal(dim, hz_dim))
		return -1;
	*hz = v * scale / hz_scale;   /* SI frequencies are rad/s */
	return isfinite(*hz) ? 0 : -1;
}

static int grid_usage(const char *text, const char *why)
{
	diag_line(stderr, "portnet: error: --freq %s: %s (expected START:STOP:N[:log|:lin], in Hz)", text, why);
	return -1;
}

int analysis_freq_grid_parse(const char *text, FreqGrid *g)
{
	char buf[256], *part[4] = {0};
	int n = 0;
	if (strlen(text) >= sizeof buf)
		return grid_usage(text, "too long");
	strcpy(buf, text);
	for (char *p = buf; p && n < 4; n++) {
		part[n] = p;
		p = strchr(p, ':');
		if (p)
			*p++ = '\0';
		if (n == 3 && p)
			return grid_usage(text, "too many fields");
	}
	if (n < 3)
		return grid_usage(text, "three fields at least");
	char *end;
	long count = strtol(part[2], &end, 10);
	if (parse_frequency(part[0], &g->start) || parse_frequency(part[1], &g->stop))
		return grid_usage(text, "START and STOP must be frequencies");
	if (*end || end == part[2] || count < 1) {
		double written = strtod(part[2], &end);   /* 1e12: a count that strtol stops reading at 'e' */
		int over = !*end && end != part[2] && written > MAX_GRID_POINTS;
		return grid_usage(text, over ? "N is more than the limit of 10000000 points"
		                             : "N must be a whole number of points, at least 1");
	}
	if (count > MAX_GRID_POINTS)
		return grid_usage(text, "N is more than the limit of 10000000 points");
	g->n = (int)count;
	g->log = 1;
	if (part[3] && strcmp(part[3], "log") && strcmp(part[3], "lin"))
		return grid_usage(text, "the spacing is log or lin");
	if (part[3])
		g->log = !strcmp(part[3], "log");
	return 0;
}

int analysis_parse_band(const char *text, double *lo, double *hi)
{
	char buf[256], *colon = NULL;
	if (strlen(text) < sizeof buf) {
		strcpy(buf, text);
		colon = strchr(buf, ':');
	}
	if (colon)
		*colon = '\0';
	if (!colon || parse_frequency(buf, lo) || parse_frequency(colon + 1, hi) || !(*hi > *lo) || *lo < 0.0) {
		diag_line(stderr, "portnet: error: --band needs FMIN:FMAX with 0 <= FMIN < FMAX (Hz), got '%s'", text);
		return -1;
	}
	return 0;
}

/* ---- groups, subsystems, units ------------------------------------------------------------ */

const SignalGroup *analysis_group(Diag *diag, const Loc *loc, const char *kind, const char *name,
                                  const SignalGroup *groups, int n_groups)
{
	for (int i = 0; i < n_groups; i++)
		if (!strcmp(groups[i].name, name))
			return &groups[i];
	char list[512] = "";
	const char *names[64] = {0};
	size_t used = 0;
	for (int i = 0; i < n_groups && i < 64; i++)
		names[i] = groups[i].name;
	for (int i = 0; i < n_groups && used < sizeof list; i++)
		used += (size_t)snprintf(list + used, sizeof list - used, "%s%s", i ? ", " : "", groups[i].name);
	const char *near = diag_nearest(name, names, n_groups < 64 ? n_groups : 64);
	if (near)
		diag_error(diag, loc, "no %s '%s' in the netlist; did you mean '%s'? (it has %s)", kind, name, near, list);
	else
		diag_error(diag, loc, "no %s '%s' in the netlist (it has %s)", kind, name, n_groups ? list : "none");
	return NULL;
}

int analysis_subsystem(const pn_ss *sys, int in_off, int nu, int out_off, int ny, pn_ss *out)
{
	int nx = sys->nx, status = pn_ss_create(out, nx, nu, ny);
	if (status)
		return status;
	if (nx)
		memcpy(out->A, sys->A, sizeof(double) * (size_t)nx * (size_t)nx);
	for (int j = 0; j < nu; j++) {
		for (int i = 0; i < nx; i++)
			out->B[(size_t)j * nx + i] = sys->B[(size_t)(in_off + j) * nx + i];
		for (int r = 0; r < ny; r++)
			out->D[(size_t)j * ny + r] = sys->D[(size_t)(in_off + j) * sys->ny + out_off + r];
	}
	for (int c = 0; c < nx; c++)
		for (int r = 0; r < ny; r++)
			out->C[(size_t)c * ny + r] = sys->C[(size_t)c * sys->ny + out_off + r];
	return 0;
}

static const char *const force_torque[6] = {"N", "N", "N", "N*m", "N*m", "N*m"};
static const char *const acc_units[6] = {"m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2"};

const char *analysis_input_unit(const Netlist *net, const char *name, int ch)
{
	for (int i = 0; i < net->n_inputs; i++) {
		if (strcmp(net->inputs[i].name, name))
			continue;
		const Source *s = &net->sources[net->inputs[i].source];
		if (s->kind == SRC_MOTOR)
			return "N*m";
		return ch >= 0 && ch < 6 ? force_torque[ch] : "";
	}
	return "";
}

const char *analysis_output_unit(const Netlist *net, const char *name, int ch)
{
	for (int i = 0; i < net->n_outputs; i++) {
		if (strcmp(net->outputs[i].name, name))
			continue;
		const Probe *p = &net->probes[net->outputs[i].probe];
		if (ch < 0 || ch >= 6)
			return "";
		return p->quantity == OUT_ACC ? acc_units[ch] : force_torque[ch];
	}
	return "";
}

const char *analysis_group_units(Arena *arena, const Netlist *net, const char *name, int input)
{
	const char *text = "";
	const char *seen[6];
	int n_seen = 0;
	for (int ch = 0; ch < 6; ch++) {
		const char *u = input ? analysis_input_unit(net, name, ch) : analysis_output_unit(net, name, ch);
		int dup = !*u;
		for (int k = 0; k < n_seen; k++)
			dup |= !strcmp(seen[k], u);
		if (dup)
			continue;
		seen[n_seen++] = u;
		text = arena_printf(arena, "%s%s%s", text, *text ? ", " : "", u);
	}
	return text;
}

/* ---- one model per parameter step ---------------------------------------------------------- */

int analysis_compile(Arena *arena, Diag *diag, const char *file, const ParamOverride *ov,
                     int n_ov, Netlist *net, Model *model)
{
	memset(model, 0, sizeof *model);
	if (resolve_file(arena, diag, file, ov, n_ov, net) || compile_netlist(arena, diag, net, model))
		return EXIT_MODEL;
	return 0;
}

int analysis_compile_step(Arena *arena, Diag *diag, const char *file, const Options *opt,
                          const Vary *vary, int k, Netlist *net, Model *model)
{
	ParamOverride *ov;
	int n_ov = vary_overrides(arena, opt, vary, k, &ov);
	return analysis_compile(arena, diag, file, ov, n_ov, net, model);
}

int analysis_check_size(const Options *opt, const Vary *vary, int n_freq)
{
	/* the curves together: a hard limit (budget.h), then a soft one that --force lifts */
	double points = (double)(vary ? vary->n : 1) * n_freq;
	if (vary && points > BUDGET_MAX_EVALUATIONS) {
		diag_line(stderr, "portnet: error: --vary %s: %d values times %d frequencies is %.3g points, more than "
		          "the limit of %d", vary->name, vary->n, n_freq, points, BUDGET_MAX_EVALUATIONS);
		return EXIT_USAGE;
	}
	if (opt->force)
		return 0;
	if (vary && points > SOFT_CURVE_POINTS) {
		diag_line(stderr, "portnet: error: --vary %s: %d values times %d frequencies is %.3g points, more than "
		          "%d; add --force to run it anyway", vary->name, vary->n, n_freq, points, SOFT_CURVE_POINTS);
		return EXIT_USAGE;
	}
	if (vary && vary->n > SOFT_VARY_VALUES) {
		diag_line(stderr, "portnet: error: --vary %s: %d values is more than %d; add --force to run it anyway",
		        vary->name, vary->n, SOFT_VARY_VALUES);
		return EXIT_USAGE;
	}
	if (n_freq > SOFT_FREQ_POINTS) {
		diag_line(stderr, "portnet: error: --freq: %d points is more than %d; add --force to run it anyway",
		        n_freq, SOFT_FREQ_POINTS);
		return EXIT_USAGE;
	}
	return 0;
}

/* ---- the files an analysis block writes (analysis.h) ----------------------------------- */
int analysis_selected(const Options *opt, const Analysis *a)
{
	return !opt->analysis || !strcmp(opt->analysis, a->name);
}

int analysis_name_outputs(Arena *arena, const Options *opt, const Netlist *net)
{
	for (int i = 0; i < net->n_analyses; i++) {
		const Analysis *a = &net->analyses[i];
		if (!analysis_selected(opt, a))
			continue;
		const Loc *loc = !opt->output && a->output ? &a->output_loc : &a->loc;
		const char *csv = opt->output ? NULL : a->output;
		int tabular = a->kind == AN_SWEEP || a->kind == AN_CAMPBELL;
		if (!csv && !opt->output && tabular)
			outfile_name(arena_printf(arena, "%s.csv", a->name), "the default output", loc);
		else
			outfile_name(csv, "output", loc);
		if (!opt->plot && a->plot)
			loc = &a->plot_loc;
		outfile_name(opt->plot ? NULL : a->plot, "plot", loc);
	}
	return outfile_check_named();
}

int analysis_vary_of(Arena *arena, Diag *diag, const Netlist *net, const AnalysisVary *block, Vary *vary)
{
	const Param *p = block->param;
	const char *spec = arena_printf(arena, "%s=%s:%s:%s", p->name, resolve_value_text(arena, p, block->si[0]),
	                                resolve_value_text(arena, p, block->si[1]), resolve_value_text(arena, p, block->si[2]));
	return vary_parse(arena, diag, net, spec, vary);
}
