/* assemble_time.c — compile time of generated netlists (bench/gen_netlists.sh): resolve +
 * causality + assembly by the tree route, and by the dense LFT route where it is affordable,
 * in the same process. Usage: assemble_time FILE [--lft]. Prints one line:
 * file elements states tree_ms [lft_ms ratio]. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "assemble.h"
#include "causality.h"
#include "resolve.h"

static double now(void)
{
	struct timespec t;
	clock_gettime(CLOCK_MONOTONIC, &t);
	return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Best of `repeat` runs, in ms; route 0 tree, 1 LFT. */
static double time_compile(const char *path, int route, int repeat, int *elements, int *states)
{
	double best = 1e300;
	for (int k = 0; k < repeat; k++) {
		Arena arena;
		Diag diag;
		arena_init(&arena);
		diag_init(&diag, stderr);
		double t0 = now();
		Netlist net;
		Causality c;
		Model m;
		int ok = !resolve_file(&arena, &diag, path, NULL, 0, &net) && !causality_assign(&arena, &diag, &net, &c) &&
		         !(route ? assemble_model_lft(&arena, &diag, &net, &c, &m) : assemble_model(&arena, &diag, &net, &c, &m));
		double t = 1e3 * (now() - t0);
		if (!ok)
			return -1;
		*elements = net.n_elements;
		*states = m.sys.nx;
		model_free(&m);
		diag_free(&diag);
		arena_free(&arena);
		best = t < best ? t : best;
	}
	return best;
}

int main(int argc, char **argv)
{
	if (argc < 2)
		return 2;
	int elements = 0, states = 0, lft = argc > 2 && !strcmp(argv[2], "--lft");
	double tree = time_compile(argv[1], 0, 3, &elements, &states);
	if (tree < 0)
		return 1;
	printf("%-28s %6d elements %7d states  tree %9.2f ms  %7.2f us/element", argv[1], elements, states,
	       tree, 1e3 * tree / elements);
	if (lft) {
		double dense = time_compile(argv[1], 1, 1, &elements, &states);
		printf("  dense LFT %9.2f ms  (tree is %.1fx faster)", dense, dense / tree);
	}
	printf("\n");
	return 0;
}
