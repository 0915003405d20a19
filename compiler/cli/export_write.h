/* export_write.h — the matrix and name-list writers that `export --format m|json` and
 * `export --lfr` share (export_write.c). Numbers with %.17g, which reads back to the same
 * double; names through escape.h. */
#ifndef PORTNET_EXPORT_WRITE_H
#define PORTNET_EXPORT_WRITE_H

#include <stdio.h>

/* NAME = [ rows ];  (zeros(r, c) when empty), M column-major rows x cols. */
void export_m_matrix(FILE *fp, const char *name, const double *M, int rows, int cols);
/* NAME = {'a'; 'b'};  (cell(0, 1) when count is 0) from names[offset .. offset+count-1]. */
void export_m_names(FILE *fp, const char *name, const char *const *names, int offset, int count);
/*   "NAME": [[...], ...],  one row per line. */
void export_json_matrix(FILE *fp, const char *name, const double *M, int rows, int cols);
/*   "NAME": ["a", "b"], */
void export_json_names(FILE *fp, const char *name, const char *const *names, int offset,
                       int count);

#endif
