/* budget.h — the size budget: every count a netlist controls that drives the compiler's memory
 * or time, with its limit. Each is checked before the allocation or the work it drives, with a
 * diagnostic at the statement that asked for it, so that no netlist can exhaust memory or hang
 * the compiler (docs/LANGUAGE.md, Limits, lists these with the other limits). */
#ifndef PORTNET_BUDGET_H
#define PORTNET_BUDGET_H

enum {
	/* statements resolved, a module's body counted once per instance: bounds a module
	 * instantiated in a fan-out (two instances of one that has two of ...: 2^32 elements);
	 * a statement costs about 2 KB (100,000 params: 240 MB; a fan-out of instances and
	 * params stops at the limit having used 0.45 GB) */
	BUDGET_MAX_STATEMENTS = 250000,
	/* elements after module expansion, about 10 KB each (a fan-out of bodies stops at the
	 * limit having used 0.6 GB; a rigid chain of 50,000 bodies assembles in 0.8 GB, 4 s) */
	BUDGET_MAX_ELEMENTS = 60000,
	/* states, inputs or outputs of one signal block (a sum of 2^20 signs of 1000 channels
	 * asked for a 10^9 x 10^6 D) */
	BUDGET_MAX_BLOCK_SIGNALS = 4096,
	/* states of the assembled model, and its inputs and outputs: A is dense, 800 MB at the
	 * limit, and every analysis is cubic in the states */
	BUDGET_MAX_STATES = 10000,
	BUDGET_MAX_CHANNELS = 10000,
	/* frequency points of one analysis summed over its curves (vary values times grid
	 * points): a point of the 36-state pointing model takes about 10 us and 40 bytes of
	 * results (10^7 points of one curve: 100 s, 0.4 GB, 0.76 GB of CSV), so a vary of 10^4
	 * values over a grid of 10^7 points, each legal alone, would ask for 10^11 */
	BUDGET_MAX_EVALUATIONS = 10000000
};

#endif
