/* fmu_host.c — an FMI 2.0 importer written from the standard, for the FMU that `portnet
 * emit-fmu` makes of netlists/rwa_isolator_on_spacecraft.pn (run.sh shows the commands): no
 * importer is installable here. It reads the unpacked FMU's modelDescription.xml for the GUID
 * and the value references (by name and causality), dlopens binaries/linux64/rwa_sc.so and
 * drives it through the standard's calling sequences (FMI 2.0 sections 3.2.3 and 4.2.4):
 *
 *   co-simulation  fmi2Instantiate, the wheel speed set (a tunable parameter, changed every
 *                  step as it spins up), fmi2SetupExperiment, Enter/ExitInitializationMode,
 *                  2000 fmi2DoStep of one step each, the outputs read, fmi2Terminate,
 *                  fmi2FreeInstance; against the same run of `emit-c --dt` (linked here as
 *                  ref_*): y = C x + D u after each step, limit 1e-12 of the largest |y|;
 *   refusals       a wrong GUID (shorter, a prefix, longer, empty: no instance), a step of
 *                  1.5 model steps, of NaN, a wheel speed outside the declared range
 *                  (fmi2Error, logged);
 *   model exchange fmi2SetContinuousStates, inputs, fmi2GetDerivatives and the outputs
 *                  against ref_derivatives at random x and u, limit 1e-12.
 *
 *   fmu_host FMU_DIR */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2.h"
#include "ref.h"

static int failures;

static void report(const char *check, double measured, double limit)
{
	int ok = measured <= limit;
	printf("%-4s fmu-%-20s %.2e (limit %.0e)\n", ok ? "ok" : "FAIL", check, measured, limit);
	failures += !ok;
}

static int logged;
static char logged_name[32];     /* the instance name of the last message */
static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
	(void)env, (void)status, (void)category, (void)message;
	snprintf(logged_name, sizeof logged_name, "%s", name ? name : "(null)");
	logged++;
}

static void *allocate(size_t n, size_t size) { return calloc(n, size); }

/* ---- modelDescription.xml ------------------------------------------------------------------- */

typedef struct {
	char guid[64];
	unsigned x[REF_NX], u[REF_NU], y[REF_NY], omega;
	int nx, nu, ny, has_omega, n_vars;
} Description;

/* The value of attribute key in the element text at e (up to its end), or "". */
static void attribute(const char *e, const char *key, char *out, size_t size)
{
	char pattern[64];
	snprintf(pattern, sizeof pattern, " %s=\"", key);
	const char *end = strchr(e, '>'), *at = strstr(e, pattern);
	out[0] = '\0';
	if (!at || (end && at > end))
		return;
	at += strlen(pattern);
	size_t n = strcspn(at, "\"");
	snprintf(out, size, "%.*s", (int)(n < size ? n : size - 1), at);
}

static char *slurp(const char *path)
{
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return NULL;
	static char text[1 << 20];
	size_t n = fread(text, 1, sizeof text - 1, fp);
	fclose(fp);
	text[n] = '\0';
	return text;
}

static int describe(const char *dir, Description *d)
{
	char path[4096], value[256], causality[32], name[256];
	snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
	const char *text = slurp(path);
	memset(d, 0, sizeof *d);
	if (!text)
		return -1;
	attribute(strstr(text, "<fmiModelDescription"), "guid", d->guid, sizeof d->guid);
	for (const char *e = strstr(text, "<ScalarVariable"); e; e = strstr(e + 1, "<ScalarVariable")) {
		attribute(e, "valueReference", value, sizeof value);
		attribute(e, "causality", causality, sizeof causality);
		attribute(e, "name", name, sizeof name);
		unsigned vr = (unsigned)strtoul(value, NULL, 10);
		d->n_vars++;
		if (!strcmp(causality, "input") && d->nu < REF_NU)
			d->u[d->nu++] = vr;
		else if (!strcmp(causality, "output") && d->ny < REF_NY)
			d->y[d->ny++] = vr;
		else if (!strcmp(causality, "parameter") && !strcmp(name, "Omega")) {
			d->omega = vr;
			d->has_omega = 1;
		} else if (!strcmp(causality, "local") && strncmp(name, "der(", 4) && d->nx < REF_NX)
			d->x[d->nx++] = vr;
	}
	return d->guid[0] && d->nx == REF_NX && d->nu == REF_NU && d->ny == REF_NY && d->has_omega ? 0 : -1;
}

/* ---- the binary ----------------------------------------------------------------------------- */

typedef struct {
	fmi2Component (*instantiate)(fmi2String, fmi2Type, fmi2String, fmi2String, const fmi2CallbackFunctions *,
	                             fmi2Boolean, fmi2Boolean);
	void (*free_instance)(fmi2Component);
	fmi2Status (*setup)(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real);
	fmi2Status (*enter_init)(fmi2Component), (*exit_init)(fmi2Component), (*terminate)(fmi2Component);
	fmi2Status (*get_real)(fmi2Component, const fmi2ValueReference[], size_t, fmi2Real[]);
	fmi2Status (*set_real)(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Real[]);
	fmi2Status (*do_step)(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean);
	fmi2Status (*set_states)(fmi2Component, const fmi2Real[], size_t);
	fmi2Status (*get_derivatives)(fmi2Component, fmi2Real[], size_t);
	fmi2Status (*enter_continuous)(fmi2Component), (*enter_event)(fmi2Component);
	const char *(*version)(void);
} Api;

static void *symbol(void *lib, const char *name)
{
	void *f = dlsym(lib, name);
	if (!f) {
		fprintf(stderr, "fmu_host: the FMU does not export %s\n", name);
		exit(2);
	}
	return f;
}

static void load(const char *dir, Api *api)
{
	char path[4096];
	snprintf(path, sizeof path, "%s/binaries/linux64/rwa_sc.so", dir);
	void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
	if (!lib) {
		fprintf(stderr, "fmu_host: %s\n", dlerror());
		exit(2);
	}
	*(void **)&api->instantiate = symbol(lib, "fmi2Instantiate");
	*(void **)&api->free_instance = symbol(lib, "fmi2FreeInstance");
	*(void **)&api->setup = symbol(lib, "fmi2SetupExperiment");
	*(void **)&api->enter_init = symbol(lib, "fmi2EnterInitializationMode");
	*(void **)&api->exit_init = symbol(lib, "fmi2ExitInitializationMode");
	*(void **)&api->terminate = symbol(lib, "fmi2Terminate");
	*(void **)&api->get_real = symbol(lib, "fmi2GetReal");
	*(void **)&api->set_real = symbol(lib, "fmi2SetReal");
	*(void **)&api->do_step = symbol(lib, "fmi2DoStep");
	*(void **)&api->set_states = symbol(lib, "fmi2SetContinuousStates");
	*(void **)&api->get_derivatives = symbol(lib, "fmi2GetDerivatives");
	*(void **)&api->enter_continuous = symbol(lib, "fmi2EnterContinuousTimeMode");
	*(void **)&api->enter_event = symbol(lib, "fmi2EnterEventMode");
	*(void **)&api->version = symbol(lib, "fmi2GetVersion");
}

/* ---- the runs ------------------------------------------------------------------------------- */

static const double pi = 3.14159265358979323846;

static void inputs_at(long k, double omega, double *u)
{
	double t = k * REF_DT;
	for (int j = 0; j < REF_NU; j++)
		u[j] = 7.85e-6 * omega * omega * sin(omega * t + j);
}

static double co_simulation(const Api *api, const Description *d, const fmi2CallbackFunctions *cb, int *wrong)
{
	char name[] = "cs";
	fmi2Component c = api->instantiate(name, fmi2CoSimulation, d->guid, "", cb, fmi2False, fmi2False);
	ref_params p;
	ref_state s;
	memset(name, 'X', 2);   /* the FMU's messages must still say "cs" */
	double u[REF_NU], y[REF_NY], yr[REF_NY], err = 0, size = 0;
	if (!c)
		return INFINITY;
	ref_default_params(&p);
	ref_init(&s, NULL);
	*wrong |= api->setup(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK || api->enter_init(c) != fmi2OK ||
	          api->exit_init(c) != fmi2OK;
	for (long k = 0; k < 2000 && !*wrong; k++) {
		p.Omega = 2 * pi * (10 + 20 * k * REF_DT);     /* 10 Hz to 50 Hz in 2 s */
		inputs_at(k, p.Omega, u);
		*wrong |= api->set_real(c, &d->omega, 1, &p.Omega) != fmi2OK || api->set_real(c, d->u, REF_NU, u) != fmi2OK;
		*wrong |= api->do_step(c, k * REF_DT, REF_DT, fmi2True) != fmi2OK || api->get_real(c, d->y, REF_NY, y) != fmi2OK;
		*wrong |= ref_step(&p, &s, u, NULL) != 0;
		ref_derivatives(&p, s.x, u, NULL, yr);
		for (int i = 0; i < REF_NY; i++) {
			err = fmax(err, fabs(y[i] - yr[i]));
			size = fmax(size, fabs(yr[i]));
		}
	}
	/* refusals: a step that is not a whole number of model steps; a speed outside the range */
	int before = logged;
	double too_fast = 2 * pi * 150;
	*wrong |= api->do_step(c, 2, 1.5 * REF_DT, fmi2True) != fmi2Error;
	*wrong |= api->do_step(c, 2, NAN, fmi2True) != fmi2Error || api->do_step(c, 2, 1e300, fmi2True) != fmi2Error;
	*wrong |= api->set_real(c, &d->omega, 1, &too_fast) != fmi2OK || api->do_step(c, 2, REF_DT, fmi2True) != fmi2Error;
	*wrong |= logged != before + 4 || strcmp(logged_name, "cs") != 0;
	*wrong |= api->terminate(c) != fmi2OK;
	api->free_instance(c);
	return size > 0 ? err / size : INFINITY;
}

static double model_exchange(const Api *api, const Description *d, const fmi2CallbackFunctions *cb, int *wrong)
{
	fmi2Component c = api->instantiate("me", fmi2ModelExchange, d->guid, "", cb, fmi2False, fmi2False);
	ref_params p;
	double x[REF_NX], u[REF_NU], dx[REF_NX], dr[REF_NX], y[REF_NY], yr[REF_NY], err = 0, size = 0;
	if (!c)
		return INFINITY;
	ref_default_params(&p);
	p.Omega = 2 * pi * 40;
	*wrong |= api->set_real(c, &d->omega, 1, &p.Omega) != fmi2OK || api->setup(c, fmi2False, 0, 0, fmi2False, 0) != fmi2OK;
	*wrong |= api->enter_init(c) != fmi2OK || api->exit_init(c) != fmi2OK || api->enter_event(c) != fmi2OK ||
	          api->enter_continuous(c) != fmi2OK;
	unsigned long long seed = 7;
	for (int trial = 0; trial < 20 && !*wrong; trial++) {
		for (int i = 0; i < REF_NX; i++) {
			seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
			x[i] = (double)(seed >> 11) / 9007199254740992.0 - 0.5;
		}
		inputs_at(trial, p.Omega, u);
		*wrong |= api->set_states(c, x, REF_NX) != fmi2OK || api->set_real(c, d->u, REF_NU, u) != fmi2OK;
		*wrong |= api->get_derivatives(c, dx, REF_NX) != fmi2OK || api->get_real(c, d->y, REF_NY, y) != fmi2OK;
		ref_derivatives(&p, x, u, dr, yr);
		for (int i = 0; i < REF_NX; i++) {
			err = fmax(err, fabs(dx[i] - dr[i]));
			size = fmax(size, fabs(dr[i]));
		}
		for (int i = 0; i < REF_NY; i++) {
			err = fmax(err, fabs(y[i] - yr[i]));
			size = fmax(size, fabs(yr[i]));
		}
	}
	*wrong |= api->terminate(c) != fmi2OK;
	api->free_instance(c);
	return size > 0 ? err / size : INFINITY;
}

int main(int argc, char **argv)
{
	Description d;
	Api api;
	if (argc != 2 || describe(argv[1], &d)) {
		fprintf(stderr, "usage: fmu_host FMU_DIR (an unpacked FMU of rwa_isolator_on_spacecraft.pn)\n");
		return 2;
	}
	load(argv[1], &api);
	fmi2CallbackFunctions cb = {logger, allocate, free, NULL, NULL};
	int wrong = strcmp(api.version(), "2.0") != 0;
	/* GUIDs that are not this FMU's: shorter, its own less its last character, its own and one
	 * more, empty; each refused and logged (the wrapper once read past the shorter string) */
	char prefix[64], longer[80];
	snprintf(prefix, sizeof prefix, "%.*s", (int)strlen(d.guid) - 1, d.guid);
	snprintf(longer, sizeof longer, "%s0", d.guid);
	const char *bad[] = {"{not-this-fmu}", prefix, longer, ""};
	for (int i = 0; i < 4; i++) {
		int before = logged;
		wrong |= api.instantiate("bad", fmi2CoSimulation, bad[i], "", &cb, fmi2False, fmi2False) != NULL;
		wrong |= logged != before + 1;
	}
	/* an unknown interface type; the name is the FMU's to copy: the host's is gone after the call */
	wrong |= api.instantiate("bad", (fmi2Type)7, d.guid, "", &cb, fmi2False, fmi2False) != NULL;
	report("guid-version", wrong, 0);
	report("variables", d.n_vars != 2 * REF_NX + REF_NU + REF_NY + 1, 0);
	wrong = 0;
	report("co-simulation", co_simulation(&api, &d, &cb, &wrong), 1e-12);
	report("cs-calls", wrong, 0);
	wrong = 0;
	report("model-exchange", model_exchange(&api, &d, &cb, &wrong), 1e-12);
	report("me-calls", wrong, 0);
	return failures ? 1 : 0;
}
