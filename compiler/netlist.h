/* netlist.h — the resolved netlist: every element flattened out of its modules, named by its
 * dotted path, with all points, inertias and stiffnesses in the global frame and SI units.
 * Built by resolve (resolve.c), read by causality, assembly and the CLI. Arena-owned. */
#ifndef PORTNET_NETLIST_H
#define PORTNET_NETLIST_H

#include "ast.h"
#include "eval.h"

typedef enum { EL_BODY, EL_SPRING, EL_FLYWHEEL, EL_APPENDAGE } ElementKind;

typedef struct {
	const char *name;
	double pos[3];        /* global position, m */
	Loc loc;
	int shares;           /* 0; or k + 1 when this port repeats port k of a rigid element, made
	                       * for a further connection there (resolve_share.c): same point, name */
} Port;

typedef struct {
	double omega;         /* natural angular frequency, rad/s */
	double zeta;          /* damping ratio */
	double participation[6]; /* at the root, global axes: sqrt(kg), sqrt(kg)*m */
	Loc loc;
} Mode;

/* A field of an element or signal block whose value depends on uncertain params (eval.h). */
typedef struct {
	const char *field;       /* "stiffness", "mode 2 freq", "port P" */
	ValueDeps dep, nonlin;
	Loc loc;
} FieldDeps;

/* Every element; which fields are used depends on kind. Rigid kinds (body, flywheel,
 * appendage) carry mass, com and inertia. */
typedef struct {
	ElementKind kind;
	const char *kind_name;   /* as written: "body", "spring", "isolator", ... */
	const char *path;        /* "rw1.bearing" */
	Loc loc;                 /* the element's name in its declaration */
	int n_ports;
	Port *ports;
	/* rigid */
	double mass, com[3], inertia[9];   /* kg, m, kg*m^2 at the CoM, global, row-major */
	/* flywheel: spin axis n and two axes completing a right-handed frame (e1 x e2 = n) */
	double axis[3], e1[3], e2[3];
	double Jr, Jz, speed;              /* kg*m^2, kg*m^2, rad/s */
	/* spring: K, C expressed at point `at` in the element's own axes R (local -> global) */
	double at[3], R[9], stiffness[36], damping[36];
	/* appendage */
	int n_modes;
	Mode *modes;
	int n_deps;              /* the fields that depend on uncertain params (lfr.c reads them) */
	FieldDeps *deps;
} Element;

typedef struct {           /* one port of one element */
	int element, port;
} PortRef;

typedef struct {
	PortRef a, b;
	Loc loc;
} Connection;

typedef struct {
	const char *name;        /* may be NULL */
	PortRef at;
	Loc loc;
} Clamp;

/* An external input: a named group of channels acting on elements. */
typedef enum { SRC_DISTURBANCE, SRC_MOTOR, SRC_LOAD } SourceKind;
typedef struct {
	SourceKind kind;
	const char *path;        /* "rw1.wheel.disturbance", "rw1.Tm", "hub.O.load" */
	int element;             /* the wheel (disturbance, motor) or the loaded element */
	int reaction;            /* SRC_MOTOR: the body taking -Tm */
	int port;                /* SRC_LOAD: the point where the wrench acts */
	int channels;            /* 5, 1, 6 */
	Loc loc;
} Source;

typedef enum { OUT_ACC, OUT_WRENCH } OutputQuantity;
typedef struct {
	OutputQuantity quantity;
	PortRef at;
	const char *path;
	Loc loc;
	int clamp;               /* CLAMP.wrench: the clamp's index + 1; else 0 */
} Probe;

/* ---- the signal side: control blocks and wires (issue 6) ---- */
typedef enum { BLK_GAIN, BLK_INTEGRATOR, BLK_PD, BLK_SS, BLK_TF, BLK_RPE_FILTER, BLK_SUM } BlockKind;

typedef struct {           /* a named group of a block's inputs or outputs */
	const char *name;
	int offset, count;
} BlockPort;

/* A linear block on SI signals: x' = A x + B u, y = C x + D u (column-major, arena). */
typedef struct {
	BlockKind kind;
	const char *kind_name;
	const char *path;
	Loc loc;
	int nx, nu, ny;
	double *A, *B, *C, *D;
	int n_in, n_out;
	BlockPort *in, *out;
	int n_deps;              /* fields that depend on uncertain params */
	FieldDeps *deps;
} SignalBlock;

typedef enum { END_SOURCE, END_PROBE, END_BLOCK_IN, END_BLOCK_OUT } EndKind;
typedef struct {           /* channels first .. first+count-1 of a source, probe or block port */
	EndKind kind;
	int index;               /* source, probe or block */
	int first, count;        /* channels within that signal (block: within the whole block) */
	Loc loc;
} Endpoint;

typedef struct {
	Endpoint from, to;       /* from a probe or block output, to a source or block input */
	Loc loc;
} Wire;

typedef struct {
	const char *name;
	int source;              /* index into sources, or -1 when the input feeds a block */
	Endpoint at;             /* always set: END_SOURCE or END_BLOCK_IN */
	Loc loc;
} InputDecl;

typedef struct {
	const char *name;
	int probe;               /* index into probes, or -1 when a block gives it */
	Endpoint at;             /* always set: END_PROBE or END_BLOCK_OUT */
	Loc loc;
} OutputDecl;

typedef struct Param {
	const char *name;
	Value value;
	const char *unit;        /* the unit it was declared with ("Hz"), NULL for SI */
	double unit_scale;       /* SI value of one declared unit */
	Loc loc;
	/* `uncertain 20 %`, `uncertain (LO, HI)`, `varying (LO, HI)` (top level only) */
	ParamRangeKind range;    /* PR_NONE: a certain param */
	double lo, hi;           /* SI, lo < hi, lo <= value <= hi */
	double percent;          /* PR_PERCENT: as written */
	Loc range_loc;
	int fixed;               /* an uncertain param fixed by --param (1) or --nominal (2): certain */
	int uncertain;           /* range && !fixed: its index among Netlist.uncertain */
} Param;

typedef struct {           /* an exported port of an instance, for `info` */
	const char *path;        /* "rw1.base" */
	PortRef ref;
	Loc loc;                 /* the `port` statement */
	int top_level;           /* exported by the file itself, not by an instance */
} ExportedPort;

typedef struct {           /* `mate PORT on TARGET` of an instance, kept for the wiring check */
	const char *instance;    /* "rw" */
	const char *prefix;      /* its elements' path prefix: "rw." */
	const char *port;        /* the instance's port as its caller names it: "rw.base" */
	const char *target;      /* the target as written: "sc.O" */
	PortRef own, onto;
	Loc loc;                 /* the clause */
} Mate;

typedef struct {           /* an instance written at the top level: where to point at its parts */
	const char *prefix;      /* "rw." */
	Loc loc;                 /* the instance statement */
} TopInstance;

typedef struct {           /* `free PART;`: the mechanical assembly of PART may float free */
	const char *path;        /* "rw" (an instance) or "rw.wheel" (an element) */
	const char *prefix;      /* an instance: its elements' path prefix "rw."; an element: NULL */
	int element;             /* an element: its index; an instance: -1 */
	Loc loc;
} FreePart;

/* ---- analysis blocks, read by declare_analysis.c into typed jobs ---- */
typedef enum { AN_SWEEP, AN_CAMPBELL, AN_POINTING, AN_HARMONIC } AnalysisKind;

typedef struct {           /* frequencies, in Hz */
	double start, stop;
	int n;
	int log;                 /* 1: logarithmic spacing, 0: linear */
} FreqGrid;

typedef struct {           /* vary PARAM = START : STEP : STOP; */
	const Param *param;      /* a top-level param of the netlist */
	double si[3];            /* START, STEP, STOP, SI */
	Loc loc;                 /* the param's name */
} AnalysisVary;

typedef struct {           /* set PARAM = VALUE; */
	const Param *param;
	double si;
	Loc loc;
} AnalysisSet;

/* One analysis block, checked. Which members are set depends on kind; frequencies in Hz,
 * everything else SI. from and to are top-level inputs and outputs; files are as written,
 * not opened. */
typedef struct {
	AnalysisKind kind;
	const Block *block;      /* as parsed */
	const char *name;
	Loc loc;                 /* the block's name */
	const char *from, *to;   /* input and output group names */
	Loc from_loc, to_loc;
	FreqGrid freq;           /* sweep, pointing */
	Loc freq_loc;
	int has_show;            /* sweep: show = ... */
	int peak;                /* peak(...) */
	int channel_in, channel_out;   /* channel(I, J), 1-based; 0: singular values */
	Loc show_loc;
	int has_band;            /* campbell */
	double band_lo, band_hi;
	int has_vary;
	AnalysisVary vary;
	int n_sets;
	AnalysisSet *sets;
	const char *output, *plot;     /* NULL when not given */
	Loc output_loc, plot_loc;
	double coef[5];          /* pointing: harmonic coefficients a, kg*m and kg*m^2 */
	int envelope;            /* pointing: normalisation = envelope (else fixed) */
	double t_delta, eps_max; /* pointing: s, rad */
	int has_speed;
	double speed;            /* pointing: rad/s */
	int speed_uncertain;     /* pointing: speed depends on an uncertain param */
	double Us, Ud, alpha_z;  /* harmonic: kg*m, kg*m^2, 1 */
	/* portnet test (every kind): the golden file (NULL: the output's name), relative to the
	 * golden folder; the tolerances (has_*: declared, else the test's defaults); the golden
	 * keeps every golden_every-th row of the result (1: all of them) */
	const char *golden;
	Loc golden_loc;
	int has_rtol, has_atol;
	double rtol, atol;
	int golden_every;
} Analysis;

typedef struct Netlist {
	int n_elements, n_connections, n_clamps, n_sources, n_probes;
	int n_inputs, n_outputs, n_params, n_exports;
	Element *elements;
	Connection *connections;
	Clamp *clamps;
	Source *sources;
	Probe *probes;
	InputDecl *inputs;       /* top-level inputs: the model's inputs, in order */
	OutputDecl *outputs;     /* top-level outputs */
	Param *params;           /* top-level params */
	ValueDeps geometry_dep;  /* uncertain params a frame or an instance placement depends on */
	Loc geometry_loc;        /* the first such value */
	int n_uncertain;         /* uncertain and varying params not fixed by --param, in order: */
	int *uncertain;          /* indices into params; bit i of a ValueDeps is uncertain[i] */
	ExportedPort *exports;
	int n_mates, n_free, n_top_instances;
	Mate *mates;
	FreePart *free_parts;
	TopInstance *top_instances;
	int n_analyses;
	Analysis *analyses;      /* top-level analysis blocks, in order */
	int n_blocks, n_wires;
	SignalBlock *blocks;
	Wire *wires;
} Netlist;

static inline int element_is_rigid(const Element *e) { return e->kind != EL_SPRING; }
/* Bodies and flywheels have an implicit load port at their CoM, index n_ports, through which
 * external wrenches (motor torques, disturbances, declared loads) reach them. */
static inline int element_has_load(const Element *e) { return e->kind == EL_BODY || e->kind == EL_FLYWHEEL; }
static inline int element_signal_ports(const Element *e) { return e->n_ports + element_has_load(e); }

#endif
