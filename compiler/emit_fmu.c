/* emit_fmu.c — the text of an FMI 2.0 FMU around emit-c's discrete model (emit_fmu.h,
 * docs/CODEGEN.md "FMU"): modelDescription.xml, with every variable, its causality and unit,
 * and the wrapper sources/fmu_NAME.c (compiler/templates/fmu.c after the model-dependent part
 * written here). Value references follow the template's layout: states, derivatives, inputs,
 * outputs, runtime parameters. */
#include "emit_fmu.h"

#include <string.h>

#include "sha256.h"

/* The wrapper and the interface's declarations, embedded by scripts/embed.sh. */
#include "template_fmi2.h"
#include "template_fmu.h"

/* XML attribute text: & < > " and control characters as character references. */
static void put_xml(FILE *fp, const char *s)
{
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '&')
			fputs("&amp;", fp);
		else if (c == '<')
			fputs("&lt;", fp);
		else if (c == '>')
			fputs("&gt;", fp);
		else if (c == '"')
			fputs("&quot;", fp);
		else if (c < 0x20)
			fprintf(fp, "&#%u;", c);
		else
			fputc(c, fp);
	}
}

/* The digest of everything the FMU's contents follow from: portnet's version, the command line
 * (options, --param values, the step) and each netlist file's SHA-256; so two FMUs of one
 * netlist made with other options have other GUIDs (FMI 2.0 section 2.2.1: the GUID ties
 * modelDescription.xml to the binary). */
void emit_fmu_guid(const EmitC *e, char out[39])
{
	Sha256 sha;
	char h[65];
	sha256_init(&sha);
	const char *parts[] = {"portnet ", e->version, "\n", e->command ? e->command : "", "\n"};
	for (size_t i = 0; i < sizeof parts / sizeof parts[0]; i++)
		sha256_update(&sha, parts[i], strlen(parts[i]));
	for (int i = 0; i < e->n_files; i++)
		sha256_update(&sha, e->digests[i], strlen(e->digests[i]));
	sha256_hex(&sha, h);
	snprintf(out, 39, "{%.8s-%.4s-%.4s-%.4s-%.12s}", h, h + 8, h + 12, h + 16, h + 20);
}

/* The SI base units of the units the header documents: exponents of kg, m, s, rad. */
static const struct {
	const char *name;
	int kg, m, s, rad;
} units[] = {
	{"m", 0, 1, 0, 0}, {"m/s", 0, 1, -1, 0}, {"m/s^2", 0, 1, -2, 0}, {"rad", 0, 0, 0, 1},
	{"rad/s", 0, 0, -1, 1}, {"rad/s^2", 0, 0, -2, 1}, {"N", 1, 1, -2, 0}, {"N*m", 1, 2, -2, 0},
};
enum { N_UNITS = sizeof units / sizeof units[0] };

static int known_unit(const char *u)
{
	for (int i = 0; i < N_UNITS; i++)
		if (!strcmp(units[i].name, u))
			return i;
	return -1;
}

static void put_unit_definitions(FILE *fp)
{
	fprintf(fp, "  <UnitDefinitions>\n");
	for (int i = 0; i < N_UNITS; i++) {
		fprintf(fp, "    <Unit name=\"%s\"><BaseUnit", units[i].name);
		if (units[i].kg)
			fprintf(fp, " kg=\"%d\"", units[i].kg);
		if (units[i].m)
			fprintf(fp, " m=\"%d\"", units[i].m);
		if (units[i].s)
			fprintf(fp, " s=\"%d\"", units[i].s);
		if (units[i].rad)
			fprintf(fp, " rad=\"%d\"", units[i].rad);
		fprintf(fp, "/></Unit>\n");
	}
	fprintf(fp, "  </UnitDefinitions>\n");
}

static void put_variable(FILE *fp, const char *name, int vr, const char *causality, const char *variability,
                         const char *initial, const char *unit, const char *extra, const char *description)
{
	fprintf(fp, "    <ScalarVariable name=\"");
	put_xml(fp, name);
	fprintf(fp, "\" valueReference=\"%d\" causality=\"%s\" variability=\"%s\"", vr, causality, variability);
	if (initial)
		fprintf(fp, " initial=\"%s\"", initial);
	if (description) {
		fprintf(fp, " description=\"");
		put_xml(fp, description);
		fprintf(fp, "\"");
	}
	fprintf(fp, "><Real");
	if (unit && known_unit(unit) >= 0)
		fprintf(fp, " unit=\"%s\"", unit);
	fprintf(fp, "%s/></ScalarVariable>\n", extra);
}

void emit_fmu_description(FILE *fp, const EmitC *e)
{
	const pn_ss *s = &e->model->sys;
	const Model *m = e->model;
	char guid[39], text[512];
	emit_fmu_guid(e, guid);
	fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"%s\" "
	            "guid=\"%s\" description=\"", e->name, guid);
	put_xml(fp, e->source);
	fprintf(fp, ": the linear model portnet assembled (x' = A x + B u, y = C x + D u; co-simulation: exact "
	            "zero-order hold at %.17g s)\" generationTool=\"portnet %s\" variableNamingConvention=\"flat\" "
	            "numberOfEventIndicators=\"0\">\n", e->discrete->dt, e->version);
	fprintf(fp, "  <ModelExchange modelIdentifier=\"%s\" completedIntegratorStepNotNeeded=\"true\">\n"
	            "    <SourceFiles><File name=\"%s.c\"/><File name=\"fmu_%s.c\"/></SourceFiles>\n  </ModelExchange>\n",
	        e->name, e->name, e->name);
	fprintf(fp, "  <CoSimulation modelIdentifier=\"%s\" canHandleVariableCommunicationStepSize=\"true\">\n"
	            "    <SourceFiles><File name=\"%s.c\"/><File name=\"fmu_%s.c\"/></SourceFiles>\n  </CoSimulation>\n",
	        e->name, e->name, e->name);
	put_unit_definitions(fp);
	fprintf(fp, "  <DefaultExperiment startTime=\"0\" stepSize=\"%.17g\"/>\n  <ModelVariables>\n", e->discrete->dt);
	int vr = 0;
	for (int i = 0; i < s->nx; i++, vr++)
		put_variable(fp, m->state_names[i], vr, "local", "continuous", "exact", emit_c_state_unit(e, i), " start=\"0\"",
		             "a state of the model");
	for (int i = 0; i < s->nx; i++, vr++) {
		char derivative[64];
		snprintf(text, sizeof text, "der(%s)", m->state_names[i]);
		snprintf(derivative, sizeof derivative, " derivative=\"%d\"", i + 1);
		put_variable(fp, text, vr, "local", "continuous", "calculated", NULL, derivative, NULL);
	}
	for (int g = 0; g < m->n_inputs; g++)
		for (int k = m->inputs[g].offset; k < m->inputs[g].offset + m->inputs[g].count; k++, vr++)
			put_variable(fp, m->input_names[k], vr, "input", "continuous", NULL, e->input_units[k], " start=\"0\"",
			             e->input_what[g]);
	for (int g = 0; g < m->n_outputs; g++)
		for (int k = m->outputs[g].offset; k < m->outputs[g].offset + m->outputs[g].count; k++, vr++)
			put_variable(fp, m->output_names[k], vr, "output", "continuous", "calculated", e->output_units[k], "",
			             e->output_what[g]);
	for (int j = 0; j < e->n_params; j++, vr++) {
		char start[64], unit[64];
		const Param *p = e->params[j].param;
		snprintf(start, sizeof start, " start=\"%.17g\"", e->params[j].nominal);
		snprintf(text, sizeof text, "runtime parameter, SI; the model was checked affine in it from %.17g to %.17g",
		         e->params[j].range[0], e->params[j].range[1]);
		emit_c_param_unit(&e->params[j], unit, sizeof unit);
		put_variable(fp, p->name, vr, "parameter", "tunable", "exact", unit, start, text);
	}
	fprintf(fp, "  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
	for (int k = 0; k < s->ny; k++)
		fprintf(fp, "      <Unknown index=\"%d\"/>\n", 2 * s->nx + s->nu + k + 1);
	fprintf(fp, "    </Outputs>\n    <Derivatives>\n");
	for (int i = 0; i < s->nx; i++)
		fprintf(fp, "      <Unknown index=\"%d\"/>\n", s->nx + i + 1);
	/* in ascending index (FMI 2.0 section 2.2.8): the derivatives come before the outputs */
	fprintf(fp, "    </Derivatives>\n    <InitialUnknowns>\n");
	for (int i = 0; i < s->nx; i++)
		fprintf(fp, "      <Unknown index=\"%d\"/>\n", s->nx + i + 1);
	for (int k = 0; k < s->ny; k++)
		fprintf(fp, "      <Unknown index=\"%d\"/>\n", 2 * s->nx + s->nu + k + 1);
	fprintf(fp, "    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
}

void emit_fmu_source(FILE *fp, const EmitC *e)
{
	char guid[39];
	emit_fmu_guid(e, guid);
	fprintf(fp, "/* fmu_%s.c — generated by portnet %s: the FMI 2.0 interface of %s.h's model; do not edit. */\n"
	            "#include \"%s.h\"\n#include \"fmi2.h\"\n\nstatic const char guid[] = \"%s\";\n\n"
	            "/* The k-th runtime parameter's field. */\nstatic double *param_slot(%s_params *p, unsigned k)\n{\n",
	        e->name, e->version, e->name, e->name, guid, e->name);
	for (int j = 0; j < e->n_params; j++)
		fprintf(fp, "\tif (k == %d)\n\t\treturn &p->%s;\n", j, e->params[j].param->name);
	fprintf(fp, "\t(void)p;\n\t(void)k;\n\treturn 0;\n}\n\n");
	char up[256];
	size_t i = 0;
	for (; e->name[i] && i + 1 < sizeof up; i++)
		up[i] = (char)(e->name[i] >= 'a' && e->name[i] <= 'z' ? e->name[i] - 'a' + 'A' : e->name[i]);
	up[i] = '\0';
	for (size_t k = 0; k < sizeof template_fmu / sizeof template_fmu[0]; k++)
		for (const char *c = template_fmu[k]; *c; c++) {
			if (c[0] == '$' && (c[1] == 'p' || c[1] == 'P')) {
				fputs(c[1] == 'p' ? e->name : up, fp);
				c++;
			} else
				fputc(*c, fp);
		}
}

void emit_fmu_fmi2_header(FILE *fp)
{
	for (size_t k = 0; k < sizeof template_fmi2 / sizeof template_fmi2[0]; k++)
		fputs(template_fmi2[k], fp);
}
