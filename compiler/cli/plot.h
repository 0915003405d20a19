/* plot.h — figures drawn by gnuplot into SVG files (--plot, and `plot =` in analysis blocks).
 *
 * A Figure is one or two panels stacked vertically (a Bode plot has magnitude over phase),
 * each with its axes and curves. The data stay the caller's (arena or job buffers) until
 * plot_write_svg returns. The SVG is written to a temporary file next to its destination
 * and renamed into place only when gnuplot succeeded, as every output of portnet is. */
#ifndef PORTNET_PLOT_H
#define PORTNET_PLOT_H

#include "arena.h"

enum { PLOT_MAX_PANELS = 2 };

typedef struct {
	const char *label;     /* legend entry; NULL: none (e.g. the 2nd..kth singular values) */
	int n;
	const double *x;       /* x[i] */
	const double *y;       /* y[i * stride] */
	int stride;
	int color;             /* curves with the same index share a colour */
	int points;            /* mark the points as well as joining them */
	int dashed;
} PlotCurve;

typedef struct {
	const char *xlabel, *ylabel;   /* with their units, e.g. "frequency (Hz)" */
	int logx, logy;
	int n_curves, cap;
	PlotCurve *curves;
} PlotPanel;

typedef struct {
	const char *title;
	const char *kind;      /* "sigma", "bode", "peak", "campbell": only alike figures merge */
	int n_panels;
	PlotPanel panels[PLOT_MAX_PANELS];
	int n_colors;          /* colour indices used so far (a merged job starts after them) */
} Figure;

void plot_add_curve(Arena *arena, PlotPanel *panel, const PlotCurve *curve);

/* Draws fig into path. Returns 0, or -1 after printing "portnet: error: ..." (gnuplot
 * missing or failing; its messages are shown then). */
int plot_write_svg(const Figure *fig, const char *path);

#endif
