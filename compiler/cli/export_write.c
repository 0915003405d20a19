/* export_write.c — matrix and name-list writers of the Octave and JSON exports. */
#include "export_write.h"

#include "escape.h"

#include <stddef.h>

void export_m_matrix(FILE *fp, const char *name, const double *M, int rows, int cols)
{
	if (rows == 0 || cols == 0) {
		fprintf(fp, "%s = zeros(%d, %d);\n", name, rows, cols);
		return;
	}
	fprintf(fp, "%s = [\n", name);
	for (int i = 0; i < rows; i++) {
		for (int j = 0; j < cols; j++)
			fprintf(fp, "%s%.17g", j ? " " : "  ", M[(size_t)j * rows + i]);
		fprintf(fp, "\n");
	}
	fprintf(fp, "];\n");
}

void export_m_names(FILE *fp, const char *name, const char *const *names, int offset, int count)
{
	if (count == 0) {
		fprintf(fp, "%s = cell(0, 1);\n", name);
		return;
	}
	fprintf(fp, "%s = {", name);
	for (int i = 0; i < count; i++) {
		fprintf(fp, "%s", i ? "; " : "");
		escape_octave(fp, names[offset + i]);
	}
	fprintf(fp, "};\n");
}

void export_json_matrix(FILE *fp, const char *name, const double *M, int rows, int cols)
{
	fprintf(fp, "  \"%s\": [", name);
	for (int i = 0; i < rows; i++) {
		fprintf(fp, "%s\n    [", i ? "," : "");
		for (int j = 0; j < cols; j++)
			fprintf(fp, "%s%.17g", j ? ", " : "", M[(size_t)j * rows + i]);
		fprintf(fp, "]");
	}
	fprintf(fp, "%s],\n", rows ? "\n  " : "");
}

void export_json_names(FILE *fp, const char *name, const char *const *names, int offset,
                       int count)
{
	fprintf(fp, "  \"%s\": [", name);
	for (int i = 0; i < count; i++) {
		fprintf(fp, "%s", i ? ", " : "");
		escape_json(fp, names[offset + i]);
	}
	fprintf(fp, "],\n");
}
