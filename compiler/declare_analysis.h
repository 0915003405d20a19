/* declare_analysis.h — analysis blocks into the typed jobs of the resolved netlist
 * (declare_analysis.c), called by resolve.c once every statement is resolved. */
#ifndef PORTNET_DECLARE_ANALYSIS_H
#define PORTNET_DECLARE_ANALYSIS_H

#include "scope.h"

enum { DECLARE_ANALYSIS_MAX_SETS = 64 };   /* set items in one block (the tool keeps 64 overrides) */

/* The index of keyword among the analysis kinds, or -1. */
int declare_analysis_kind(const char *keyword);
/* The kinds' keywords, for "did you mean"; *n of them. */
const char *const *declare_analysis_kind_names(int *n);
/* Reads and checks an analysis block of a known kind in scope s and appends its job to
 * r->net->analyses. Returns 0, or -1 after diagnostics. */
int declare_analysis_block(Resolver *r, Scope *s, const Block *b);
/* A frequency grid (Hz) is usable: rising, not negative, a logarithmic one above zero. Reports
 * at loc (NULL: the command line). Returns 0 or -1. */
int declare_analysis_freq_grid_check(Diag *diag, const Loc *loc, const FreqGrid *grid);

#endif
