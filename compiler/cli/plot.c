/* plot.c — figures through gnuplot: a script (with the data inline, as datablocks) is
 * written to an anonymous temporary file and run by gnuplot, which draws on its standard
 * output into the atomic writer's temporary file (outfile.h); that is renamed into place only
 * when gnuplot exits with success. gnuplot's own messages are kept aside and shown only when
 * it fails. */
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "escape.h"
#include "outfile.h"

/* Colour-blind-safe (Okabe and Ito) first, then more. */
static const char *const colours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                                      "#56B4E9", "#000000", "#F0E442", "#882255", "#44AA99",
                                      "#999933", "#AA4499"};

void plot_add_curve(Arena *arena, PlotPanel *panel, const PlotCurve *curve)
{
	if (panel->n_curves == panel->cap) {
		int cap = panel->cap ? 2 * panel->cap : 16;
		PlotCurve *grown = arena_alloc(arena, sizeof *grown * (size_t)cap);
		if (panel->n_curves)
			memcpy(grown, panel->curves, sizeof *grown * (size_t)panel->n_curves);
		panel->curves = grown;
		panel->cap = cap;
	}
	panel->curves[panel->n_curves++] = *curve;
}

/* Every text of a figure (titles, axis labels, legends: names and file names) is a gnuplot
 * single-quoted string written by escape_gnuplot; NULL is the empty string. */
static void put_string(FILE *fp, const char *s)
{
	escape_gnuplot(fp, s ? s : "");
}

/* A point is drawable when finite, and positive on a logarithmic axis. */
static int drawable(const PlotPanel *p, double x, double y)
{
	return isfinite(x) && isfinite(y) && (!p->logx || x > 0.0) && (!p->logy || y > 0.0);
}

static int curve_points(const PlotPanel *p, const PlotCurve *c)
{
	int n = 0;
	for (int i = 0; i < c->n; i++)
		n += drawable(p, c->x[i], c->y[(size_t)i * (size_t)c->stride]);
	return n;
}

static void put_data(FILE *fp, const PlotPanel *p, int panel, int index)
{
	const PlotCurve *c = &p->curves[index];
	fprintf(fp, "$d%d_%d << EOD\n", panel, index);
	int gap = 0;
	for (int i = 0; i < c->n; i++) {
		double x = c->x[i], y = c->y[(size_t)i * (size_t)c->stride];
		if (drawable(p, x, y)) {
			fprintf(fp, "%s%.12e %.12e\n", gap ? "\n" : "", x, y);
			gap = 0;
		} else {
			gap = 1;   /* a blank line breaks the curve where a point cannot be drawn */
		}
	}
	fprintf(fp, "EOD\n");
}

static void put_panel(FILE *fp, const PlotPanel *p, int panel)
{
	fprintf(fp, "%s logscale x\n%s logscale y\n", p->logx ? "set" : "unset", p->logy ? "set" : "unset");
	fprintf(fp, "set format y %s\n", p->logy ? "'%.0e'" : "'%g'");
	fprintf(fp, "set xlabel ");
	put_string(fp, p->xlabel);
	fprintf(fp, "\nset ylabel ");
	put_string(fp, p->ylabel);
	fprintf(fp, "\nplot ");
	int first = 1;
	for (int i = 0; i < p->n_curves; i++) {
		const PlotCurve *c = &p->curves[i];
		if (!curve_points(p, c))
			continue;
		int nc = (int)(sizeof colours / sizeof colours[0]);
		fprintf(fp, "%s$d%d_%d using 1:2 with %s lw 1.4 lc rgb '%s' dt %d ", first ? "" : ", \\\n     ",
		        panel, i, c->points ? "linespoints pt 7 ps 0.5" : "lines",
		        colours[(c->color % nc + nc) % nc], c->dashed ? 2 : 1);
		if (c->label) {
			fprintf(fp, "title ");
			put_string(fp, c->label);
		} else {
			fprintf(fp, "notitle");
		}
		first = 0;
	}
	fprintf(fp, "\n");
}

/* The script draws to gnuplot's standard output: no file name of portnet's reaches gnuplot. */
static int write_script(FILE *fp, const Figure *fig)
{
	int height = fig->n_panels > 1 ? 900 : 600, any = 0;
	fprintf(fp, "set encoding utf8\nset terminal svg size 1000,%d dynamic font 'Helvetica,13' background rgb 'white'\n", height);
	/* a fixed right margin for the legend, so that stacked panels keep the same width */
	fprintf(fp, "set termoption noenhanced\nset grid\nset key outside right top noenhanced\n"
	            "set rmargin at screen 0.76\n");
	for (int p = 0; p < fig->n_panels; p++)
		for (int i = 0; i < fig->panels[p].n_curves; i++)
			if (curve_points(&fig->panels[p], &fig->panels[p].curves[i])) {
				put_data(fp, &fig->panels[p], p, i);
				any = 1;
			}
	if (fig->n_panels > 1) {
		fprintf(fp, "set multiplot layout %d,1 title ", fig->n_panels);
		put_string(fp, fig->title);
		fprintf(fp, "\n");
	} else {
		fprintf(fp, "set title ");
		put_string(fp, fig->title);
		fprintf(fp, "\n");
	}
	for (int p = 0; p < fig->n_panels; p++)
		put_panel(fp, &fig->panels[p], p);
	if (fig->n_panels > 1)
		fprintf(fp, "unset multiplot\n");
	fprintf(fp, "set output\n");
	return any;
}

/* Runs `gnuplot /dev/stdin` reading the script from fd script, drawing to fd svg, its
 * messages to fd errs; returns its exit status (127 when it could not be started). As a file
 * argument, the script stops at its first error (read as standard input, gnuplot would go on). */
static int run_gnuplot(int script, int svg, int errs)
{
	pid_t pid = fork();
	if (pid < 0)
		return 127;
	if (pid == 0) {
		if (dup2(script, 0) < 0 || dup2(svg, 1) < 0 || dup2(errs, 2) < 0)
			_exit(127);
		execlp("gnuplot", "gnuplot", "/dev/stdin", (char *)NULL);
		_exit(127);
	}
	int status;
	while (waitpid(pid, &status, 0) < 0)
		if (errno != EINTR)
			return 127;
	return WIFEXITED(status) ? WEXITSTATUS(status) : 126;
}

static void show_messages(FILE *fp)
{
	char buf[512];
	size_t n;
	rewind(fp);
	while ((n = fread(buf, 1, sizeof buf, fp)) > 0)
		fwrite(buf, 1, n, stderr);
}

static int fail(const char *msg, const char *path)
{
	diag_line(stderr, "portnet: error: plot '%s': %s", path, msg);
	return -1;
}

/* The script and gnuplot's messages are nameless scratch files (outfile_scratch); the picture
 * goes through the atomic writer. */
static int draw(const Figure *fig, const char *path, FILE *script, FILE *errs)
{
	if (!write_script(script, fig))
		return fail("nothing to draw", path);
	if (fflush(script) || ferror(script))
		return fail("writing the gnuplot script failed", path);
	rewind(script);
	OutFile svg;
	if (outfile_open(&svg, path))
		return -1;
	fflush(svg.fp);
	int status = run_gnuplot(fileno(script), fileno(svg.fp), fileno(errs));
	if (status) {
		outfile_abort(&svg);
		if (status == 127)
			return fail("cannot run gnuplot (is it installed? Debian: gnuplot-nox)", path);
		show_messages(errs);
		return fail("gnuplot failed (its messages are above)", path);
	}
	return outfile_commit(&svg);
}

int plot_write_svg(const Figure *fig, const char *path)
{
	FILE *script = outfile_scratch(), *errs = outfile_scratch();
	int status = script && errs ? draw(fig, path, script, errs) : fail("cannot create temporary files", path);
	if (script)
		fclose(script);
	if (errs)
		fclose(errs);
	return status;
}
