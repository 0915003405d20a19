/* plot.c — figures through gnuplot: a script (with the data inline, as datablocks) is
 * written to a temporary file and run by `gnuplot SCRIPT`, which draws into a temporary
 * SVG next to the destination; that is renamed into place only when gnuplot exits with
 * success. gnuplot's own messages are kept aside and shown only when it fails. */
#define _XOPEN_SOURCE 700 /* mkstemp, fdopen */
#include "plot.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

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

/* A gnuplot single-quoted string: only ' is special, written twice. */
static void put_string(FILE *fp, const char *s)
{
	fputc('\'', fp);
	for (; s && *s; s++) {
		if (*s == '\'')
			fputc('\'', fp);
		fputc(*s, fp);
	}
	fputc('\'', fp);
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

static int write_script(FILE *fp, const Figure *fig, const char *svg)
{
	int height = fig->n_panels > 1 ? 900 : 600, any = 0;
	fprintf(fp, "set encoding utf8\nset terminal svg size 1000,%d dynamic font 'Helvetica,13' background rgb 'white'\n", height);
	fprintf(fp, "set output ");
	put_string(fp, svg);
	/* a fixed right margin for the legend, so that stacked panels keep the same width */
	fprintf(fp, "\nset termoption noenhanced\nset grid\nset key outside right top noenhanced\n"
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

/* Runs gnuplot on script with its stderr into errfd; returns its exit status (127 when it
 * could not be started). */
static int run_gnuplot(const char *script, int errfd)
{
	pid_t pid = fork();
	if (pid < 0)
		return 127;
	if (pid == 0) {
		dup2(errfd, 2);
		dup2(errfd, 1);
		execlp("gnuplot", "gnuplot", script, (char *)NULL);
		_exit(127);
	}
	int status;
	while (waitpid(pid, &status, 0) < 0)
		if (errno != EINTR)
			return 127;
	return WIFEXITED(status) ? WEXITSTATUS(status) : 126;
}

static void show_messages(int fd)
{
	char buf[512];
	ssize_t n;
	lseek(fd, 0, SEEK_SET);
	while ((n = read(fd, buf, sizeof buf)) > 0)
		fwrite(buf, 1, (size_t)n, stderr);
}

static int temp_in(char *buf, size_t size, const char *dir_of, const char *suffix)
{
	if (snprintf(buf, size, "%s%s", dir_of, suffix) >= (int)size)
		return -1;
	return mkstemp(buf);
}

/* Fails with a message; removes whatever temporary files exist. */
static int fail(const char *msg, const char *path, char *const *temps, int n)
{
	fprintf(stderr, "portnet: error: plot '%s': %s\n", path, msg);
	for (int i = 0; i < n; i++)
		if (temps[i][0])
			unlink(temps[i]);
	return -1;
}

int plot_write_svg(const Figure *fig, const char *path)
{
	char svg[4096] = "", script[4096] = "", errs[4096] = "";
	char *temps[3] = {svg, script, errs};
	const char *tmpdir = getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
	char base[4096];
	snprintf(base, sizeof base, "%s/portnet-plot", tmpdir);
	int fsvg = temp_in(svg, sizeof svg, path, ".tmp.XXXXXX");
	if (fsvg < 0) {
		svg[0] = '\0';
		return fail(strerror(errno), path, temps, 3);
	}
	mode_t mask = umask(0);   /* mkstemp makes 0600: give the picture the usual 0666 & ~umask */
	umask(mask);
	fchmod(fsvg, 0666 & ~mask);
	close(fsvg);
	int fscript = temp_in(script, sizeof script, base, ".gp.XXXXXX");
	int ferr = temp_in(errs, sizeof errs, base, ".err.XXXXXX");
	FILE *fp = fscript >= 0 ? fdopen(fscript, "w") : NULL;
	if (!fp || ferr < 0) {
		if (fscript < 0)
			script[0] = 0;
		if (ferr < 0)
			errs[0] = 0;
		if (ferr >= 0)
			close(ferr);
		return fail("cannot create temporary files", path, temps, 3);
	}
	int any = write_script(fp, fig, svg);
	int bad = fclose(fp) != 0;
	if (!any || bad) {
		close(ferr);
		return fail(bad ? "writing the gnuplot script failed" : "nothing to draw", path, temps, 3);
	}
	int status = run_gnuplot(script, ferr);
	if (status)
		show_messages(ferr);
	close(ferr);
	if (status == 127)
		return fail("cannot run gnuplot (is it installed? Debian: gnuplot-nox)", path, temps, 3);
	if (status)
		return fail("gnuplot failed (its messages are above)", path, temps, 3);
	unlink(script);
	unlink(errs);
	if (rename(svg, path)) {
		char *only[1] = {svg};
		return fail(strerror(errno), path, only, 1);
	}
	return 0;
}
