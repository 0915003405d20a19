/* emit_fmu.h — the text of an FMI 2.0 FMU (Model Exchange and Co-Simulation) around the model
 * emit-c writes with --dt (zero-order hold): modelDescription.xml, the wrapper source and the
 * FMI 2.0 declarations (docs/CODEGEN.md "FMU"). cli_emit.c compiles and zips them. */
#ifndef PORTNET_EMIT_FMU_H
#define PORTNET_EMIT_FMU_H

#include <stdio.h>

#include "emit_c.h"

/* The FMU's GUID, "{8-4-4-4-12 hex digits}" from the SHA-256 of portnet's version, e->command
 * and the netlist files' digests. */
void emit_fmu_guid(const EmitC *e, char out[39]);
/* modelDescription.xml; e->discrete must be set. */
void emit_fmu_description(FILE *fp, const EmitC *e);
/* sources/fmu_NAME.c: the model-dependent part, then compiler/templates/fmu.c. */
void emit_fmu_source(FILE *fp, const EmitC *e);
/* sources/fmi2.h: compiler/templates/fmi2.h. */
void emit_fmu_fmi2_header(FILE *fp);

#endif
