/* fmu.c — the FMI 2.0 wrapper (Model Exchange and Co-Simulation) of every FMU that `portnet
 * emit-fmu` writes (docs/CODEGEN.md, "FMU"), over the model emit-c writes with --dt: the
 * lines below the marker go into the FMU's sources/fmu_NAME.c, "pnmodel" replaced by NAME,
 * after what emit_fmu.c writes first (the stand-in above the marker: the GUID and the
 * runtime parameters' slots).
 *
 * Value references: 0 .. NX-1 the states, NX .. 2NX-1 their derivatives, then the NU inputs,
 * the NY outputs and the NP runtime parameters (tunable), as modelDescription.xml lists them.
 * Model Exchange: the importer integrates x' = A x + B u (NAME_derivatives). Co-Simulation:
 * fmi2DoStep advances the exact zero-order hold of step NAME_DT (NAME_step), so a
 * communication step must be a whole number of NAME_DT; the outputs are y = C x + D u. */

/* ---- stand-in ------------------------------------------------------------------------------- */
#define PNMODEL_NX 2
#define PNMODEL_NU 1
#define PNMODEL_NY 1
#define PNMODEL_NP 1
#define PNMODEL_DT 0.001
typedef struct {
	double Omega;
} pnmodel_params;
typedef struct {
	double x[PNMODEL_NX + 1];
} pnmodel_state;
static void pnmodel_default_params(pnmodel_params *p) { p->Omega = 1; }
static void pnmodel_derivatives(const pnmodel_params *p, const double *x, const double *u, double *dx, double *y)
{
	if (dx) {
		dx[0] = x[1];
		dx[1] = -p->Omega * x[0] + u[0];
	}
	if (y)
		y[0] = x[0];
}
static void pnmodel_init(pnmodel_state *s, const double *x0) { s->x[0] = x0 ? x0[0] : 0; s->x[1] = x0 ? x0[1] : 0; }
static int pnmodel_step(const pnmodel_params *p, pnmodel_state *s, const double *u, double *y)
{
	(void)p, (void)u, (void)y, (void)s;
	return 0;
}
#include "fmi2.h"
static const char guid[] = "{00000000-0000-0000-0000-000000000000}";
static double *param_slot(pnmodel_params *p, unsigned k)
{
	return k == 0 ? &p->Omega : 0;
}

/* ==== emit-c copies every line below this one into NAME.c ==================================== */
/* ---- the FMI 2.0 interface ------------------------------------------------------------------ */

enum {
	VR_X = 0, VR_DX = PNMODEL_NX, VR_U = 2 * PNMODEL_NX, VR_Y = 2 * PNMODEL_NX + PNMODEL_NU,
	VR_P = 2 * PNMODEL_NX + PNMODEL_NU + PNMODEL_NY, VR_END = VR_P + PNMODEL_NP
};

typedef struct {
	fmi2CallbackFunctions cb;
	fmi2String name;          /* a copy of the importer's, after the instance */
	fmi2Type type;
	pnmodel_params p;
	pnmodel_state s;          /* Co-Simulation: its x is the state */
	double x[PNMODEL_NX + 1]; /* Model Exchange: the state the importer set */
	double u[PNMODEL_NU + 1];
	double time;
} instance;

static fmi2Status fail(instance *m, fmi2String message)
{
	if (m && m->cb.logger)
		m->cb.logger(m->cb.componentEnvironment, m->name, fmi2Error, "logStatusError", message);
	return fmi2Error;
}

static double *state_of(instance *m)
{
	return m->type == fmi2CoSimulation ? m->s.x : m->x;
}

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories, const fmi2String categories[])
{
	(void)loggingOn, (void)nCategories, (void)categories;
	return c ? fmi2OK : fmi2Error;
}

/* 1 when a and b are the same string: stops at the first difference or at the end of the
 * shorter one, so it never reads past either (a GUID of another length is refused, not read
 * beyond its end). */
static int same_text(const char *a, const char *b)
{
	size_t i = 0;
	while (a[i] != '\0' && a[i] == b[i])
		i++;
	return a[i] == b[i];
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions *functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
	(void)fmuResourceLocation, (void)visible, (void)loggingOn;
	if (!functions || !functions->allocateMemory || !functions->freeMemory || !fmuGUID || !instanceName ||
	    (fmuType != fmi2ModelExchange && fmuType != fmi2CoSimulation))
		return 0;
	if (!same_text(guid, fmuGUID)) {
		if (functions->logger)
			functions->logger(functions->componentEnvironment, instanceName, fmi2Error, "logStatusError",
			                  "the GUID is not this FMU's: modelDescription.xml and the binary differ");
		return 0;
	}
	size_t length = 0;
	while (instanceName[length] != '\0')
		length++;
	/* the instance and, after it, a copy of its name (the importer's may not outlive this call) */
	instance *m = (instance *)functions->allocateMemory(1, sizeof(instance) + length + 1);
	if (!m)
		return 0;
	char *name = (char *)(m + 1);
	for (size_t i = 0; i <= length; i++)
		name[i] = instanceName[i];
	m->cb = *functions;
	m->name = name;
	m->type = fmuType;
	fmi2Reset(m);
	return m;
}

void fmi2FreeInstance(fmi2Component c)
{
	instance *m = (instance *)c;
	if (m)
		m->cb.freeMemory(m);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
	(void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
	if (!c)
		return fmi2Error;
	((instance *)c)->time = startTime;
	return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2ExitInitializationMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }
fmi2Status fmi2Terminate(fmi2Component c) { return c ? fmi2OK : fmi2Error; }

fmi2Status fmi2Reset(fmi2Component c)
{
	instance *m = (instance *)c;
	if (!m)
		return fmi2Error;
	pnmodel_default_params(&m->p);
	pnmodel_init(&m->s, 0);
	for (int i = 0; i <= PNMODEL_NX; i++)
		m->x[i] = 0;
	for (int i = 0; i <= PNMODEL_NU; i++)
		m->u[i] = 0;
	m->time = 0;
	return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
	instance *m = (instance *)c;
	double dx[PNMODEL_NX + 1], y[PNMODEL_NY + 1];
	if (!m || (nvr && (!vr || !value)))
		return fmi2Error;
	pnmodel_derivatives(&m->p, state_of(m), m->u, dx, y);
	for (size_t k = 0; k < nvr; k++) {
		unsigned r = vr[k];
		if (r >= VR_END)
			return fail(m, "fmi2GetReal: no such value reference");
		value[k] = r < VR_DX ? state_of(m)[r] : r < VR_U ? dx[r - VR_DX] : r < VR_Y ? m->u[r - VR_U]
		         : r < VR_P ? y[r - VR_Y] : *param_slot(&m->p, r - VR_P);
	}
	return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
	instance *m = (instance *)c;
	if (!m || (nvr && (!vr || !value)))
		return fmi2Error;
	for (size_t k = 0; k < nvr; k++) {
		unsigned r = vr[k];
		if (r >= VR_U && r < VR_Y)
			m->u[r - VR_U] = value[k];
		else if (r >= VR_P && r < VR_END)
			*param_slot(&m->p, r - VR_P) = value[k];
		else if (r < VR_DX)   /* a state's start value, before initialization */
			state_of(m)[r] = value[k];
		else
			return fail(m, "fmi2SetReal: only inputs, parameters and start values of states can be set");
	}
	return fmi2OK;
}

static fmi2Status none(fmi2Component c, size_t nvr)
{
	return c && nvr == 0 ? fmi2OK : fail((instance *)c, "this FMU has only Real variables");
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
	(void)vr, (void)value;
	return none(c, nvr);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
	(void)vr, (void)value;
	return none(c, nvr);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
	(void)vr, (void)value;
	return none(c, nvr);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
	(void)vr, (void)value;
	return none(c, nvr);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
	(void)vr, (void)value;
	return none(c, nvr);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
	(void)vr, (void)value;
	return none(c, nvr);
}

/* modelDescription.xml says canGetAndSetFMUstate="false", canSerializeFMUstate="false" and
 * providesDirectionalDerivative="false": an importer does not call these. */
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
	(void)state;
	return fail((instance *)c, "fmi2GetFMUstate: not supported");
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
	(void)state;
	return fail((instance *)c, "fmi2SetFMUstate: not supported");
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
	(void)state;
	return fail((instance *)c, "fmi2FreeFMUstate: not supported");
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
	(void)state, (void)size;
	return fail((instance *)c, "fmi2SerializedFMUstateSize: not supported");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte serialized[], size_t size)
{
	(void)state, (void)serialized, (void)size;
	return fail((instance *)c, "fmi2SerializeFMUstate: not supported");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serialized[], size_t size, fmi2FMUstate *state)
{
	(void)serialized, (void)size, (void)state;
	return fail((instance *)c, "fmi2DeSerializeFMUstate: not supported");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[], size_t nUnknown,
                                        const fmi2ValueReference vKnown[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
	(void)vUnknown, (void)nUnknown, (void)vKnown, (void)nKnown, (void)dvKnown, (void)dvUnknown;
	return fail((instance *)c, "fmi2GetDirectionalDerivative: not supported");
}

/* ---- Model Exchange ------------------------------------------------------------------------- */

fmi2Status fmi2EnterEventMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *eventInfo)
{
	if (!c || !eventInfo)
		return fmi2Error;
	eventInfo->newDiscreteStatesNeeded = fmi2False;
	eventInfo->terminateSimulation = fmi2False;
	eventInfo->nominalsOfContinuousStatesChanged = fmi2False;
	eventInfo->valuesOfContinuousStatesChanged = fmi2False;
	eventInfo->nextEventTimeDefined = fmi2False;
	eventInfo->nextEventTime = 0;
	return fmi2OK;
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { return c ? fmi2OK : fmi2Error; }

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
	(void)noSetFMUStatePriorToCurrentPoint;
	if (!c || !enterEventMode || !terminateSimulation)
		return fmi2Error;
	*enterEventMode = fmi2False;
	*terminateSimulation = fmi2False;
	return fmi2OK;
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
	if (!c)
		return fmi2Error;
	((instance *)c)->time = time;
	return fmi2OK;
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
	instance *m = (instance *)c;
	if (!m || nx != PNMODEL_NX || (nx && !x))
		return fail(m, "fmi2SetContinuousStates: wrong number of states");
	for (size_t i = 0; i < nx; i++)
		m->x[i] = x[i];
	return fmi2OK;
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
	instance *m = (instance *)c;
	if (!m || nx != PNMODEL_NX || (nx && !derivatives))
		return fail(m, "fmi2GetDerivatives: wrong number of states");
	pnmodel_derivatives(&m->p, m->x, m->u, derivatives, 0);
	return fmi2OK;
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
	(void)eventIndicators;
	return c && ni == 0 ? fmi2OK : fail((instance *)c, "fmi2GetEventIndicators: there are none");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
	instance *m = (instance *)c;
	if (!m || nx != PNMODEL_NX || (nx && !x))
		return fail(m, "fmi2GetContinuousStates: wrong number of states");
	for (size_t i = 0; i < nx; i++)
		x[i] = m->x[i];
	return fmi2OK;
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
	if (!c || nx != PNMODEL_NX || (nx && !x_nominal))
		return fail((instance *)c, "fmi2GetNominalsOfContinuousStates: wrong number of states");
	for (size_t i = 0; i < nx; i++)
		x_nominal[i] = 1;
	return fmi2OK;
}

/* ---- Co-Simulation -------------------------------------------------------------------------- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
	(void)vr, (void)order, (void)value;
	return c && nvr == 0 ? fmi2OK : fail((instance *)c, "inputs are held over a step: no input derivatives");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
	(void)vr, (void)order, (void)value;
	return c && nvr == 0 ? fmi2OK : fail((instance *)c, "fmi2GetRealOutputDerivatives: not supported");
}

/* Whole steps of PNMODEL_DT: a communication step of n PNMODEL_DT (to 1e-9 of one) takes n
 * steps of the exact zero-order hold, the inputs held. */
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
	instance *m = (instance *)c;
	(void)noSetFMUStatePriorToCurrentPoint;
	if (!m || m->type != fmi2CoSimulation)
		return fmi2Error;
	double steps = communicationStepSize / PNMODEL_DT;
	/* the range first: converting a NaN, an infinity or a huge quotient to long is undefined */
	if (!(steps >= 0.5 && steps < 1e9))
		return fail(m, "fmi2DoStep: the communication step must be a whole number of the model's step");
	long n = (long)(steps + 0.5);
	if (!(steps - n < 1e-9 && n - steps < 1e-9))
		return fail(m, "fmi2DoStep: the communication step must be a whole number of the model's step");
	for (long k = 0; k < n; k++)
		if (pnmodel_step(&m->p, &m->s, m->u, 0))
			return fail(m, "fmi2DoStep: a runtime parameter is outside the range the model was made for");
	m->time = currentCommunicationPoint + communicationStepSize;
	return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
	return fail((instance *)c, "fmi2CancelStep: steps are not asynchronous");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
	(void)s, (void)value;
	return fail((instance *)c, "fmi2GetStatus: steps are not asynchronous");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
	instance *m = (instance *)c;
	if (!m || !value || s != fmi2LastSuccessfulTime)
		return fail(m, "fmi2GetRealStatus: only fmi2LastSuccessfulTime");
	*value = m->time;
	return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
	(void)s, (void)value;
	return fail((instance *)c, "fmi2GetIntegerStatus: not supported");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
	(void)s, (void)value;
	return fail((instance *)c, "fmi2GetBooleanStatus: not supported");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
	(void)s, (void)value;
	return fail((instance *)c, "fmi2GetStringStatus: not supported");
}
